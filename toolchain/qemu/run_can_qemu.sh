#!/usr/bin/env bash
# The SocketCAN guest (vcan0): run_qemu_guest.sh's `can` profile, under the name the can-qemu
# test has always called.   usage: run_can_qemu.sh GUEST_BINARY WORK_DIR [guest args...]
exec "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/run_qemu_guest.sh" can "$@"
