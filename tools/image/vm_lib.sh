# The one library of the robot image (make image, make image-boot) and of the
# QEMU/vcan scripts (tests/vm/fw_on_vcan.sh, tests/unit/can_bus/run_in_vm.sh,
# tests/scripts/image_*.sh); sourced, not run, from the repository root.
#
# The recipe: Debian's PREEMPT_RT kernel (linux-image-rt-amd64), fetched with
# apt-get download and unpacked, boots under QEMU with TCG (a KVM guest hangs
# at "Booting from ROM" on the development hosts) from a busybox initramfs.
# Hosts whose own kernel has no SocketCAN get real vcan that way. TCG is
# exact for behaviour but slow: timing figures come from the host.
#
# Every function returns non-zero (after a one-line message) instead of
# exiting, except vm_need_tools and vm_fetch_kernel, which exit 77 (skipped)
# like the test scripts themselves.
#
#   vm_need_tools [TOOL...]           exit 77 unless qemu, busybox, gzip, apt-get, dpkg (and TOOLs) exist
#   vm_fetch_kernel [DIR]             Debian's RT kernel .deb downloaded into DIR (default
#                                     build/downloads, kept by make clean, removed by make
#                                     distclean) and unpacked there (cached); OMNILEAP_KERNEL_DEB=FILE
#                                     uses that .deb instead (offline, or a pinned kernel).
#                                     Sets VM_KPKG, VM_KDEB, VM_KVER, VM_KDIR (modules), VM_VMLINUZ
#   vm_module_closure NAME...         the modules NAME... and every module they depend on (the
#                                     "depends=" of each .ko's .modinfo), dependencies first, one
#                                     path relative to VM_KDIR a line; no depmod/kmod needed
#   vm_robot_binary                   the static robot binary an image test packs: the config's
#                                     (make robot) if built, else build/image-test/omnileap-fw
#                                     (linked by make test); sets VM_FW. Exits 77 in a sanitizer
#                                     build (ASan cannot link static), 1 when neither is built
#   vm_initrd_root ROOT               fresh initramfs tree: busybox, /proc /sys /dev /tmp, vcan modules in /mod
#   vm_init_preamble                  prints the start of a test /init: mounts, vcan modules loaded
#   vm_add_vcan N...                  prints /init lines creating and raising vcanN
#   vm_pack ROOT OUT                  reproducible newc cpio + gzip of ROOT into OUT (below)
#   vm_boot INITRD LOG [TIMEOUT_S] [APPEND]
#                                     boots it (TCG, VM_SMP vCPUs (default 2), 512 MB, serial console to LOG,
#                                     CRs and escapes stripped; APPEND: more kernel parameters,
#                                     VM_VMLINUZ the kernel; VM_QEMU_ARGS more QEMU options (devices);
#                                     VM_WATCH=REGEX prints matching console
#                                     lines as they arrive; VM_ON_LINE=FUNC is called with
#                                     each console line as it arrives); the exit status of
#                                     qemu/timeout
#   vm_add_dynamic ROOT PROGRAM...    copies PROGRAMs (dynamically linked host programs, e.g.
#                                     can-utils' candump) into ROOT/bin with the shared
#                                     libraries and the loader ldd names, at their host paths
#
# Reproducible archives (vm_pack): every file's mtime is set to
# SOURCE_DATE_EPOCH (default: the commit time of HEAD, else 0), owners are
# 0:0, modes are normalised (0755 for executables and directories, else
# 0644), the file list is sorted bytewise (LC_ALL=C), GNU cpio writes it with
# --reproducible (inode and device numbers from the list, not the disk), and
# gzip -n leaves out the name and time. The same tree gives the same bytes.

VM_DOWNLOADS=${VM_DOWNLOADS:-build/downloads}

vm_need_tools() {
  local t
  for t in qemu-system-x86_64 busybox gzip apt-get dpkg "$@"; do
    command -v "$t" >/dev/null || {
      echo "skipped: $t not installed (bash tools/install-deps.sh --vm: qemu-system-x86 --no-install-recommends, busybox-static, cpio, can-utils, xz-utils)"
      exit 77
    }
  done
}

vm_fetch_kernel() {
  local dir=${1:-$VM_DOWNLOADS}
  mkdir -p "$dir" || { echo "cannot create the download cache $dir"; exit 1; }
  if [ -n "${OMNILEAP_KERNEL_DEB:-}" ]; then
    VM_KDEB=$OMNILEAP_KERNEL_DEB
    [ -f "$VM_KDEB" ] || { echo "OMNILEAP_KERNEL_DEB=$VM_KDEB: no such file"; exit 1; }
    VM_KPKG=$(basename "$VM_KDEB" | sed 's/_.*//')
  else
    VM_KPKG=$(apt-cache depends linux-image-rt-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
    [ -n "$VM_KPKG" ] || { echo "skipped: apt-cache knows no linux-image-rt-amd64 (apt-get update?)"; exit 77; }
    # One fetch at a time (make test runs several VM tests together): the
    # others wait for the lock, then find the .deb and the unpacked tree.
    exec {_vm_lock}>"$dir/.fetch.lock" && flock "$_vm_lock"
    VM_KDEB=$(ls "$dir/$VM_KPKG"_*.deb 2>/dev/null | head -1)
    if [ -z "$VM_KDEB" ]; then
      echo "downloading $VM_KPKG into $dir (apt-get download, once)" >&2
      (cd "$dir" && apt-get download "$VM_KPKG" >/dev/null 2>&1) || { echo "skipped: apt-get download $VM_KPKG failed (no network or no apt source)"; exit 77; }
      VM_KDEB=$(ls "$dir/$VM_KPKG"_*.deb 2>/dev/null | head -1)
      [ -n "$VM_KDEB" ] || { echo "skipped: apt-get download $VM_KPKG left no .deb in $dir"; exit 77; }
    fi
  fi
  local kroot="$dir/kroot-$(basename "$VM_KDEB" .deb)"
  if [ ! -d "$kroot/lib/modules" ]; then
    rm -rf "$kroot.tmp"
    dpkg -x "$VM_KDEB" "$kroot.tmp" && mv "$kroot.tmp" "$kroot" || { echo "dpkg -x $VM_KDEB failed"; exit 1; }
  fi
  [ -n "${_vm_lock:-}" ] && { exec {_vm_lock}>&-; _vm_lock=; }
  VM_KVER=$(ls "$kroot/lib/modules" | head -1)
  VM_KDIR="$kroot/lib/modules/$VM_KVER/kernel"
  VM_VMLINUZ="$kroot/boot/vmlinuz-$VM_KVER"
  VM_KCONFIG="$kroot/boot/config-$VM_KVER"
  [ -f "$VM_VMLINUZ" ] || { echo "no kernel image $VM_VMLINUZ"; exit 1; }
}

# The depends= field of a .ko (its .modinfo section: NUL-separated key=value).
_vm_moddeps() {
  objcopy -O binary --only-section=.modinfo "$1" /dev/stdout 2>/dev/null | tr '\0' '\n' | sed -n 's/^depends=//p' | tr ',' ' '
}

vm_module_closure() {
  command -v objcopy >/dev/null || { echo "objcopy (binutils) is needed to read the modules' dependencies"; return 1; }
  local -A path=() state=()
  local f key out=()  # keys: module names as the kernel compares them ("can-raw" == "can_raw")
  while IFS= read -r f; do
    key=${f##*/}; key=${key%.ko}; key=${key//-/_}
    path[$key]=$f
  done < <(cd "$VM_KDIR" && find . -name '*.ko' | sed 's|^\./||' | LC_ALL=C sort)
  # Depth-first, dependencies before the module; deps of one module sorted.
  _vm_visit() {
    local k=$1 d
    case "${state[$k]:-}" in done) return 0 ;; busy) echo "module dependency cycle at $k"; return 1 ;; esac
    [ -n "${path[$k]:-}" ] || { echo "module $k not in $VM_KDIR"; return 1; }
    state[$k]=busy
    for d in $(_vm_moddeps "$VM_KDIR/${path[$k]}" | tr ' ' '\n' | LC_ALL=C sort -u); do
      _vm_visit "${d//-/_}" || return 1
    done
    state[$k]=done
    out+=("${path[$k]}")
  }
  local m
  for m in "$@"; do _vm_visit "${m//-/_}" || return 1; done
  printf '%s\n' "${out[@]}"
}

# The modules vcan needs, in load order (vcan depends on can-dev).
VM_CAN_MODULES="net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko"

vm_robot_binary() {
  local config=${OMNILEAP_CONFIG:-mini_cheetah} robot
  robot=$(make --no-print-directory -s CONFIG="$config" print-ROBOT_BIN | sed 's/^ROBOT_BIN = //')
  if [ -f "$robot" ]; then VM_FW=$robot; else VM_FW=build/image-test/omnileap-fw; fi
  [ -f "$VM_FW" ] && return 0
  [ -n "${OMNILEAP_VARIANT:-}" ] && { echo "skipped: no static robot binary in the $OMNILEAP_VARIANT build"; exit 77; }
  echo "FAIL: neither $robot nor $VM_FW is built (make test links the second)"
  exit 1
}

vm_initrd_root() {
  local r=$1 m
  rm -rf "$r" && mkdir -p "$r"/{bin,proc,sys,dev,tmp,mod} || return 1
  cp "$(command -v busybox)" "$r/bin/busybox" || return 1
  for m in $VM_CAN_MODULES; do
    cp "$VM_KDIR/$m" "$r/mod/" || { echo "module $m missing in $VM_KDIR"; return 1; }
  done
}

vm_add_dynamic() {
  local r=$1 p f
  shift
  for p in "$@"; do
    f=$(command -v "$p") || { echo "$p is not installed"; return 1; }
    cp "$f" "$r/bin/" || return 1
    # ldd lines: "libc.so.6 => /lib/.../libc.so.6 (0x...)" and "/lib64/ld-linux-x86-64.so.2 (0x...)".
    for f in $(ldd "$f" | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'); do
      mkdir -p "$r$(dirname "$f")" && cp -L "$f" "$r$f" || { echo "cannot copy $f (a library of $p)"; return 1; }
    done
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

vm_source_date_epoch() {
  if [ -n "${SOURCE_DATE_EPOCH:-}" ]; then echo "$SOURCE_DATE_EPOCH"; return; fi
  git log -1 --format=%ct 2>/dev/null || echo 0
}

vm_pack() {
  local r=$1 out=$2 sde
  sde=$(vm_source_date_epoch)
  [[ "$sde" =~ ^[0-9]+$ ]] || { echo "SOURCE_DATE_EPOCH=$sde is not a whole number of seconds"; return 1; }
  # Modes and times normalised in place, so the archive depends only on
  # the files' contents and names.
  find "$r" -type d -exec chmod 0755 {} + &&
    find "$r" -type f -perm /111 -exec chmod 0755 {} + &&
    find "$r" -type f ! -perm /111 -exec chmod 0644 {} + &&
    find "$r" -exec touch -h -d "@$sde" {} + || { echo "cannot normalise the modes and times under $r"; return 1; }
  if cpio --help 2>/dev/null | grep -q -- --reproducible; then
    (cd "$r" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --reproducible --quiet | gzip -n -6) > "$out"
  else
    # busybox cpio: same order and contents; inode numbers come from the disk.
    (cd "$r" && find . -mindepth 1 | LC_ALL=C sort | busybox cpio -o -H newc 2>/dev/null | gzip -n -6) > "$out"
  fi
  [ "${PIPESTATUS[0]}" -eq 0 ] && [ -s "$out" ] || { echo "packing $r into $out failed"; return 1; }
}

# Console text without CRs and terminal escapes.
_vm_clean() { tr -d '\r' | sed -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1bc//g'; }

# The complete console lines of RAW after the first $_vm_seen, to VM_WATCH
# (printed with the seconds since T0) and VM_ON_LINE.
_vm_feed() {
  local raw=$1 t0=$2 n line
  n=$(wc -l < "$raw")
  [ "$n" -gt "$_vm_seen" ] || return 0
  while IFS= read -r line; do
    [ -n "${VM_WATCH:-}" ] && grep -qE -- "$VM_WATCH" <<<"$line" && echo "[+$(( $(date +%s) - t0 )) s] $line"
    [ -n "${VM_ON_LINE:-}" ] && "$VM_ON_LINE" "$line"
  done < <(sed -n "$((_vm_seen + 1)),${n}p" "$raw" | _vm_clean)
  _vm_seen=$n
}

vm_boot() {
  local initrd=$1 log=$2 limit=${3:-900} append=${4:-} rc pid t0
  _vm_seen=0
  # -accel tcg: a KVM guest hangs at "Booting from ROM" on these hosts.
  # -cpu max: TCG's widest CPU (AVX2 and FMA since QEMU 7.2), so a robot
  # binary built for the robot's CPU runs unchanged.
  t0=$(date +%s)
  timeout "$limit" qemu-system-x86_64 -accel tcg -cpu max -smp "${VM_SMP:-2}" -m 512 -nographic -no-reboot -nic none \
    -kernel "$VM_VMLINUZ" -initrd "$initrd" ${VM_QEMU_ARGS:-} \
    -append "console=ttyS0 quiet panic=-1 $append" < /dev/null > "$log.raw" 2>&1 &
  pid=$!
  # VM_WATCH=REGEX: console lines matching it are printed as they arrive,
  # with the host's seconds since the start (progress of a long boot).
  # VM_ON_LINE=FUNC: every console line is passed to FUNC as it arrives
  # (in this shell, so FUNC may keep counters), the last ones after QEMU ended.
  if [ -n "${VM_WATCH:-}${VM_ON_LINE:-}" ]; then
    while kill -0 "$pid" 2>/dev/null; do
      sleep 1
      _vm_feed "$log.raw" "$t0"
    done
  fi
  wait "$pid"
  rc=$?
  [ -n "${VM_WATCH:-}${VM_ON_LINE:-}" ] && _vm_feed "$log.raw" "$t0"
  # CRs and the terminal escapes of the console (the first line after boot
  # starts with them) stripped, so result lines can be matched at ^.
  _vm_clean < "$log.raw" > "$log" && rm -f "$log.raw"
  return $rc
}
