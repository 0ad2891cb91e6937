#!/usr/bin/env bash
# Runs a statically linked test binary inside a QEMU guest on Debian's stock kernel, for kernel
# drivers the development and CI kernels lack (they cannot load modules either).
#   usage: run_qemu_guest.sh PROFILE GUEST_BINARY WORK_DIR [guest args...]
# PROFILE says what the guest's /init sets up before it runs the binary:
#   can   loads can, can-raw, can-dev, vcan; creates and raises vcan0 (AF_CAN, SocketCAN)
#   v4l2  loads vivid and its dependencies (vivid.order, from fetch_kernel.sh) with one video
#         capture node, /dev/video0, whose input 0 is vivid's webcam
# Then /init prints "LABMM_GUEST_EXIT=<code>" and powers off. QEMU exits 0 whatever happened
# inside, so the verdict is that console line: this script exits with the guest's code (1 if
# none was printed), 77 (CTest skip) when qemu-system-x86_64 or a static busybox is missing.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PROFILE=${1:?profile (can | v4l2)}
GUEST=${2:?guest binary}
WORK=${3:?work directory}
shift 3
case "$PROFILE" in
  can | v4l2) ;;
  *) echo "run_qemu_guest: unknown profile '$PROFILE' (can | v4l2)"; exit 2 ;;
esac

command -v qemu-system-x86_64 >/dev/null || { echo "run_qemu_guest: qemu-system-x86_64 missing (package qemu-system-x86)"; exit 77; }
# A static ELF has no program interpreter (readelf: binutils, there with the compiler).
is_static() { ! readelf -l "$(readlink -f "$1")" 2>/dev/null | grep -q 'program interpreter'; }
BUSYBOX=$(command -v busybox || true)
if [ -z "$BUSYBOX" ] || ! is_static "$BUSYBOX"; then
  echo "run_qemu_guest: a static busybox is needed (package busybox-static)"; exit 77
fi
if ! is_static "$GUEST"; then
  echo "run_qemu_guest: $GUEST must be statically linked"; exit 2
fi

KERNEL_DIR=$("$HERE/fetch_kernel.sh")

ROOT="$WORK/initramfs"
rm -rf "$ROOT"
mkdir -p "$ROOT"/{bin,sbin,dev,proc,sys,tmp,lib/modules}
cp "$BUSYBOX" "$ROOT/bin/busybox"
for applet in sh mount insmod ip echo poweroff sleep cat; do ln -s busybox "$ROOT/bin/$applet"; done
if [ "$PROFILE" = can ]; then
  MODULES="can can-raw can-dev vcan"
else
  MODULES=$(tr '\n' ' ' <"$KERNEL_DIR/vivid.order")
fi
for m in $MODULES; do cp "$KERNEL_DIR/$m.ko" "$ROOT/lib/modules/"; done
cp "$GUEST" "$ROOT/guest"
ARGS=""
for a in "$@"; do ARGS="$ARGS '$a'"; done
cat >"$ROOT/init" <<INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev 2>/dev/null
for m in $MODULES; do
  case \$m in
    # One instance, only a video capture node (not vivid's output, VBI, radio, SDR, touch and
    # metadata nodes), one input: the webcam (discrete sizes, frame intervals, Y16 among its
    # formats).
    vivid) insmod /lib/modules/\$m.ko n_devs=1 node_types=0x1 num_inputs=1 input_types=0x0 ;;
    *) insmod /lib/modules/\$m.ko ;;
  esac || echo "init: insmod \$m failed"
done
if [ "$PROFILE" = can ]; then
  ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "init: vcan0 setup failed"
fi
/guest $ARGS
echo "LABMM_GUEST_EXIT=\$?"
poweroff -f
INIT
chmod +x "$ROOT/init"
(cd "$ROOT" && find . | cpio -o -H newc --quiet | gzip -1) >"$WORK/initramfs.cpio.gz"

LOG="$WORK/console.log"
# TCG: these VMs have no KVM. -no-reboot with panic=-1 turns a guest panic into an exit.
timeout 150 qemu-system-x86_64 -accel tcg -m 512 -smp 1 -nographic -no-reboot -net none \
  -kernel "$KERNEL_DIR/vmlinuz" -initrd "$WORK/initramfs.cpio.gz" \
  -append 'console=ttyS0 panic=-1 quiet' </dev/null | tee "$LOG" || true

CODE=$(tr -d '\r' <"$LOG" | sed -n 's/.*LABMM_GUEST_EXIT=\([0-9]*\).*/\1/p' | tail -n 1)
if [ -z "$CODE" ]; then
  echo "run_qemu_guest: no exit line on the guest console (boot failed or timed out)"
  exit 1
fi
exit "$CODE"
