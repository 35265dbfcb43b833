# Shared boot block of the QEMU/vcan scripts (tests/vm/fw_on_vcan.sh,
# tests/unit/can_bus/run_in_vm.sh); sourced, not run. The recipe: hosts whose
# kernel is built without SocketCAN (socket(PF_CAN) fails with EAFNOSUPPORT,
# no vcan link type) boot Debian's PREEMPT_RT kernel, fetched with
# apt-get download and unpacked, under QEMU with TCG (a KVM guest hangs at
# "Booting from ROM" on such hosts) from a busybox initramfs that loads
# can, can-raw, can-dev and vcan, creates the vcan links, runs static
# binaries, prints a marker line and powers off. TCG is exact for behaviour
# but slow: timing figures come from the host. Every function returns non-zero (after a
# one-line message) instead of exiting, except vm_need_tools and
# vm_fetch_kernel, which exit 77 (skipped) like the scripts themselves.
#
#   vm_need_tools                     exit 77 unless qemu, busybox, gzip, apt-get, dpkg exist
#   vm_fetch_kernel DIR               Debian's RT kernel unpacked into DIR/kroot (cached);
#                                     sets VM_KVER, VM_KDIR (modules), VM_VMLINUZ
#   vm_initrd_root ROOT               fresh initramfs tree: busybox, /proc /sys /dev /tmp, CAN modules in /mod
#   vm_init_preamble                  prints the start of /init: mounts, modules loaded
#   vm_add_vcan N...                  prints /init lines creating and raising vcanN
#   vm_pack ROOT OUT                  newc cpio + gzip of ROOT into OUT
#   vm_boot INITRD LOG [TIMEOUT_S]    boots it (TCG, 2 vCPUs, 512 MB, serial console to LOG,
#                                     CRs and escapes stripped); the exit status of qemu/timeout

vm_need_tools() {
  local t
  for t in qemu-system-x86_64 busybox gzip apt-get dpkg; do
    command -v "$t" >/dev/null || {
      echo "skipped: $t not installed (apt-get install --no-install-recommends qemu-system-x86 busybox-static)"
      exit 77
    }
  done
}

vm_fetch_kernel() {
  local dir=$1 kpkg
  mkdir -p "$dir"
  if [ ! -d "$dir/kroot/lib/modules" ]; then
    kpkg=$(apt-cache depends linux-image-rt-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
    [ -n "$kpkg" ] || { echo "skipped: apt-cache knows no linux-image-rt-amd64"; exit 77; }
    (cd "$dir" && apt-get download "$kpkg" >/dev/null 2>&1) || { echo "skipped: apt-get download $kpkg failed"; exit 77; }
    dpkg -x "$dir"/"$kpkg"_*.deb "$dir/kroot" || { echo "dpkg -x of $kpkg failed"; exit 1; }
  fi
  VM_KVER=$(ls "$dir/kroot/lib/modules" | head -1)
  VM_KDIR="$dir/kroot/lib/modules/$VM_KVER/kernel"
  VM_VMLINUZ="$dir/kroot/boot/vmlinuz-$VM_KVER"
  [ -f "$VM_VMLINUZ" ] || { echo "no kernel image $VM_VMLINUZ"; exit 1; }
}

# The modules vcan needs, in load order (vcan depends on can-dev).
VM_CAN_MODULES="net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko"

vm_initrd_root() {
  local r=$1 m
  rm -rf "$r" && mkdir -p "$r"/{bin,proc,sys,dev,tmp,mod} || return 1
  cp "$(command -v busybox)" "$r/bin/busybox" || return 1
  for m in $VM_CAN_MODULES; do
    cp "$VM_KDIR/$m" "$r/mod/" || { echo "module $m missing in $VM_KDIR"; return 1; }
  done
}

vm_init_preamble() {
  cat <<'INIT'
#!/bin/busybox sh
echo   # the console's last line is "Booting from ROM..": results start on a line of their own
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mkdir -p /dev/pts && mount -t devpts devpts /dev/pts; mount -t tmpfs tmp /tmp
for m in can can-raw can-dev vcan; do insmod /mod/$m.ko || echo "insmod $m failed"; done
INIT
}

vm_add_vcan() {
  local i
  for i in "$@"; do echo "ip link add dev vcan$i type vcan && ip link set up vcan$i"; done
}

vm_pack() {
  local r=$1 out=$2
  (cd "$r" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1) > "$out"
}

vm_boot() {
  local initrd=$1 log=$2 limit=${3:-900} rc
  # -accel tcg: a KVM guest hangs at "Booting from ROM" on these hosts.
  timeout "$limit" qemu-system-x86_64 -accel tcg -cpu max -smp 2 -m 512 -nographic -no-reboot \
    -kernel "$VM_VMLINUZ" -initrd "$initrd" \
    -append "console=ttyS0 quiet panic=-1" > "$log.raw" 2>&1
  rc=$?
  # CRs and the terminal escapes of the console (the first line after boot
  # starts with them) stripped, so result lines can be matched at ^.
  tr -d '\r' < "$log.raw" | sed -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1bc//g' > "$log" && rm -f "$log.raw"
  return $rc
}
