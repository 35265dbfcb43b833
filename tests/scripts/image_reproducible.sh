#!/usr/bin/env bash
# The robot image (tools/image/build_image.sh, make image) built twice from
# the same inputs, in two folders, the second under another umask and a
# second later (other modes and mtimes on disk): the initramfs and the
# manifest must be byte-identical. Also checked, on the first build:
#  - the size budget: robot binary <= 2,000,000 bytes, initramfs <= 8,000,000
#    compressed (printed);
#  - the manifest: one "initramfs/<path> SIZE SHA256" line per file of the
#    archive, exactly the archive's files (cpio -t), sizes and hashes of the
#    image files right, last line "total BYTES" = their sum;
#  - the archive: /init executable, the robot binary, no simulator (no
#    omnileap-robot-emu; tests/scripts/robot_binary_no_hil.sh checks the
#    binary's symbols), the CAN modules, and a
#    load order with every module after its dependencies (can before
#    can-raw, can-dev before vcan and gs_usb, usbcore before gs_usb).
# The robot binary is build/robot/<config>/<cpu>/omnileap-fw when make robot
# (or make image) built it, else the same program from the test build's
# objects, linked static and stripped (build/image-test/omnileap-fw, which
# make test links): the packing does not depend on which. Skipped (77) when
# the kernel package cannot be downloaded or cpio/busybox are missing.
set -u
unset MAKEFLAGS MFLAGS MAKELEVEL
cd "$(dirname "$0")/../.." || exit 2
. tools/image/vm_lib.sh
for t in cpio busybox objcopy apt-get dpkg; do
  command -v "$t" >/dev/null || { echo "skipped: $t not installed (bash tools/install-deps.sh --vm)"; exit 77; }
done
config=${OMNILEAP_CONFIG:-mini_cheetah}
vm_robot_binary && fw=$VM_FW
echo "image_reproducible: robot binary $fw"
vm_fetch_kernel   # exits 77 with the reason when the kernel cannot be downloaded
tmp=build/image-test/repro
rm -rf "$tmp" && mkdir -p "$tmp" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
export SOURCE_DATE_EPOCH=1798070400  # fixed: the check is about the inputs, not the commit

bash tools/image/build_image.sh --fw "$fw" --out "$tmp/a" --config "$config" > "$tmp/a.log" 2>&1 || { cat "$tmp/a.log"; fail "first build failed"; }
sleep 1
(umask 077 && bash tools/image/build_image.sh --fw "$fw" --out "$tmp/b" --config "$config") > "$tmp/b.log" 2>&1 || { cat "$tmp/b.log"; fail "second build failed"; }
grep -E 'image: (robot binary [0-9]+|initramfs)' "$tmp/a.log"
ha=$(sha256sum < "$tmp/a/initramfs.cpio.gz" | cut -d' ' -f1)
hb=$(sha256sum < "$tmp/b/initramfs.cpio.gz" | cut -d' ' -f1)
[ "$ha" = "$hb" ] || fail "two builds from the same inputs differ: initramfs $ha vs $hb"
cmp -s "$tmp/a/manifest.txt" "$tmp/b/manifest.txt" || fail "the two manifests differ: $(diff "$tmp/a/manifest.txt" "$tmp/b/manifest.txt" | head -5)"
echo "image_reproducible: two builds, one initramfs: sha256 $ha"

a=$tmp/a
m=$a/manifest.txt
fw_size=$(stat -c %s "$fw"); rd_size=$(stat -c %s "$a/initramfs.cpio.gz")
echo "image_reproducible: budget: robot binary $fw_size <= 2000000, initramfs $rd_size <= 8000000 bytes"
[ "$fw_size" -le 2000000 ] || fail "robot binary $fw_size bytes, over 2000000"
[ "$rd_size" -le 8000000 ] || fail "initramfs $rd_size bytes, over 8000000"

# The manifest's initramfs lines are exactly the archive's files.
gzip -dc "$a/initramfs.cpio.gz" | (mkdir -p "$tmp/x" && cd "$tmp/x" && cpio -id --quiet) || fail "the initramfs does not unpack"
listed=$(grep '^initramfs/' "$m" | cut -d' ' -f1 | sed 's|^initramfs/||')
actual=$(cd "$tmp/x" && find . -type f | sed 's|^\./||' | LC_ALL=C sort)
[ "$listed" = "$actual" ] || fail "manifest and archive list different files: $(diff <(echo "$listed") <(echo "$actual") | head -5)"
while read -r p s h; do
  case "$p" in
    initramfs/*) f="$tmp/x/${p#initramfs/}" ;;
    image/*) f="$a/${p#image/}" ;;
    total) [ -z "$h" ] || fail "bad last line '$p $s $h'"; continue ;;
    *) fail "manifest line '$p $s $h' is neither initramfs/ nor image/" ;;
  esac
  [ "$(stat -c %s "$f")" = "$s" ] || fail "$p: manifest size $s, file $(stat -c %s "$f")"
  [ "$(sha256sum < "$f" | cut -d' ' -f1)" = "$h" ] || fail "$p: manifest hash differs from the file"
done < "$m"
sum=$(grep '^image/' "$m" | awk '{s += $2} END {print s}')
[ "$(tail -n 1 "$m")" = "total $sum" ] || fail "last line '$(tail -n 1 "$m")', expected 'total $sum'"
for f in vmlinuz initramfs.cpio.gz cmdline.txt grub.cfg; do grep -q "^image/$f " "$m" || fail "manifest has no image/$f"; done

# Contents.
[ -x "$tmp/x/init" ] || fail "/init missing or not executable"
cmp -s "$tmp/x/bin/omnileap-fw" "$fw" || fail "/bin/omnileap-fw is not $fw"
[ ! -e "$tmp/x/bin/omnileap-robot-emu" ] || fail "the image carries the simulator (omnileap-robot-emu)"
order=$tmp/x/lib/modules/$VM_KVER/load-order
[ -f "$order" ] || fail "no load order in the initramfs"
pos() { grep -n "/$1\.ko$" "$order" | cut -d: -f1; }
for k in can can-raw can-dev vcan gs_usb peak_usb slcan usbcore xhci-pci; do
  [ -n "$(pos $k)" ] || fail "module $k missing from the load order"
  [ -f "$tmp/x/lib/modules/$VM_KVER/$(grep "/$k\.ko$" "$order")" ] || fail "module $k listed but not in the archive"
done
before() { [ "$(pos "$1")" -lt "$(pos "$2")" ] || fail "load order: $1 must come before $2"; }
before can can-raw; before can-dev vcan; before can-dev gs_usb; before usbcore gs_usb; before usb-common usbcore; before xhci-hcd xhci-pci
grep -q 'isolcpus=.*1' "$a/cmdline.txt" && grep -q 'nohz_full=1' "$a/cmdline.txt" && grep -q 'rcu_nocbs=1' "$a/cmdline.txt" \
  || fail "cmdline.txt does not keep core 1 for the firmware: $(cat "$a/cmdline.txt")"
echo "image_reproducible: ok: $(grep -c '^initramfs/' "$m") files, $(wc -l < "$order") modules, manifest checked; $(tail -n 1 "$m") bytes"
