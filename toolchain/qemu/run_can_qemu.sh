#!/usr/bin/env bash
# Runs a statically linked test binary inside a QEMU guest with a real kernel CAN stack (vcan0),
# because the development and CI kernels have no AF_CAN.
#   usage: run_can_qemu.sh GUEST_BINARY WORK_DIR [guest args...]
# The guest's /init loads can, can-raw, can-dev, vcan; creates and raises vcan0; runs the binary;
# prints "LABMM_GUEST_EXIT=<code>" and powers off. QEMU exits 0 whatever happened inside, so
# the verdict is that console line: this script exits with the guest's code (1 if none was
# printed), 77 (CTest skip) when qemu-system-x86_64 is not installed.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
GUEST=${1:?guest binary}
WORK=${2:?work directory}
shift 2

command -v qemu-system-x86_64 >/dev/null || { echo "run_can_qemu: qemu-system-x86_64 missing (package qemu-system-x86)"; exit 77; }
# A static ELF has no program interpreter (readelf: binutils, there with the compiler).
is_static() { ! readelf -l "$(readlink -f "$1")" 2>/dev/null | grep -q 'program interpreter'; }
BUSYBOX=$(command -v busybox || true)
if [ -z "$BUSYBOX" ] || ! is_static "$BUSYBOX"; then
  echo "run_can_qemu: a static busybox is needed (package busybox-static)"; exit 77
fi
if ! is_static "$GUEST"; then
  echo "run_can_qemu: $GUEST must be statically linked"; exit 2
fi

KERNEL_DIR=$("$HERE/fetch_kernel.sh")

ROOT="$WORK/initramfs"
rm -rf "$ROOT"
mkdir -p "$ROOT"/{bin,sbin,dev,proc,sys,tmp,lib/modules}
cp "$BUSYBOX" "$ROOT/bin/busybox"
for applet in sh mount insmod ip echo poweroff sleep cat; do ln -s busybox "$ROOT/bin/$applet"; done
cp "$KERNEL_DIR"/{can,can-raw,can-dev,vcan}.ko "$ROOT/lib/modules/"
cp "$GUEST" "$ROOT/guest"
ARGS=""
for a in "$@"; do ARGS="$ARGS '$a'"; done
cat >"$ROOT/init" <<INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev 2>/dev/null
for m in can can-raw can-dev vcan; do
  insmod /lib/modules/\$m.ko || echo "init: insmod \$m failed"
done
ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "init: vcan0 setup failed"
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
  echo "run_can_qemu: no exit line on the guest console (boot failed or timed out)"
  exit 1
fi
exit "$CODE"
