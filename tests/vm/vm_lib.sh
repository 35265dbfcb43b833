# Shared boot block of the QEMU/vcan scripts (tests/vm/fw_on_vcan.sh,
# tests/unit/can_bus/run_in_vm.sh); sourced, not run. Why TCG: a KVM guest
# hangs at "Booting from ROM" on the hosts this was written on. Every
# function returns non-zero (after a one-line message) instead of exiting,
# except vm_need_tools and vm_fetch_kernel, which exit 77 (skipped) like the
# scripts themselves.
#
#   vm_need_tools                     qemu-system-x86 and busybox-static through
#                                     tools/install-deps.sh --vm (installs them as root,
#                                     else prints the command); exit 77 if still missing
#   vm_fetch_kernel                   Debian's RT kernel unpacked into $VM_CACHE/kernel/kroot
#                                     (downloaded once, kept outside build/ so make clean
#                                     keeps it; make distclean removes it); sets VM_KVER,
#                                     VM_KDIR (modules), VM_VMLINUZ
#   vm_initrd_root ROOT               fresh initramfs tree: busybox, /proc /sys /dev /tmp, CAN modules in /mod
#   vm_init_preamble                  prints the start of /init: mounts, modules loaded
#   vm_add_vcan N...                  prints /init lines creating and raising vcanN
#   vm_pack ROOT OUT                  newc cpio + gzip of ROOT into OUT
#   vm_boot INITRD LOG [TIMEOUT_S]    boots it (TCG, 2 vCPUs, 512 MB, serial console to LOG,
#                                     CRs and escapes stripped), printing a progress line
#                                     every 30 s; the exit status of qemu/timeout

# Downloads: the same folder as make distclean's (Makefile OMNILEAP_CACHE).
VM_CACHE=${XDG_CACHE_HOME:-$HOME/.cache}/omnileap

vm_need_tools() {
  local t
  bash tools/install-deps.sh --vm || { echo "skipped: the VM packages are missing (see above)"; exit 77; }
  for t in qemu-system-x86_64 busybox gzip apt-get dpkg; do
    command -v "$t" >/dev/null || {
      echo "skipped: $t not installed (apt-get install --no-install-recommends qemu-system-x86 busybox-static)"
      exit 77
    }
  done
}

vm_fetch_kernel() {
  local dir=$VM_CACHE/kernel kpkg
  mkdir -p "$dir"
  # A kernel unpacked by an older version of these scripts into build/vm-can/
  # is moved to the cache instead of downloaded again.
  if [ ! -d "$dir/kroot/lib/modules" ] && [ -d build/vm-can/kroot/lib/modules ]; then
    rm -rf "$dir/kroot" && mv build/vm-can/kroot "$dir/kroot" && mv build/vm-can/*.deb "$dir/" 2>/dev/null
  fi
  if [ ! -d "$dir/kroot/lib/modules" ]; then
    kpkg=$(apt-cache depends linux-image-rt-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
    [ -n "$kpkg" ] || { echo "skipped: apt-cache knows no linux-image-rt-amd64"; exit 77; }
    echo "downloading $kpkg (~70 MB, once) into $dir"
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
  local initrd=$1 log=$2 limit=${3:-900} rc qpid t0 n last
  # -accel tcg: a KVM guest hangs at "Booting from ROM" on these hosts.
  echo "booting the VM (QEMU TCG; console in $log, a progress line every 30 s, at most $limit s)"
  timeout "$limit" qemu-system-x86_64 -accel tcg -cpu max -smp 2 -m 512 -nographic -no-reboot \
    -kernel "$VM_VMLINUZ" -initrd "$initrd" \
    -append "console=ttyS0 quiet panic=-1" < /dev/null > "$log.raw" 2>&1 &
  qpid=$!
  t0=$(date +%s)
  n=0
  while kill -0 "$qpid" 2>/dev/null; do
    sleep 1
    n=$((n + 1))
    if [ $((n % 30)) -eq 0 ]; then
      last=$(tr -d '\r' < "$log.raw" | sed -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' | grep -v '^\s*$' | tail -1 | cut -c1-100)
      echo "  VM running $(( $(date +%s) - t0 )) s; console: ${last:-(nothing yet)}"
    fi
  done
  wait "$qpid"
  rc=$?
  # CRs and the terminal escapes of the console (the first line after boot
  # starts with them) stripped, so result lines can be matched at ^.
  tr -d '\r' < "$log.raw" | sed -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1bc//g' > "$log" && rm -f "$log.raw"
  return $rc
}
