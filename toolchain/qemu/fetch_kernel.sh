#!/usr/bin/env bash
# Fetches Debian's stock kernel (the package linux-image-amd64 depends on; the cloud kernel has
# no CAN and no vivid) and extracts into a cache directory, once: vmlinuz, the four CAN modules,
# and the V4L2 test driver vivid with every module it needs. The package ships no modules.dep
# (depmod writes it on install), so the dependencies are read where depmod reads them: the
# `depends=` field of each module's .modinfo section (objcopy). `vivid.order` lists the closure
# in load order (dependencies first), for insmod.
#   usage: fetch_kernel.sh [CACHE_DIR]    prints the directory holding vmlinuz and *.ko
# The .deb is downloaded with `apt-get download` (not installed: no root needed). Modules that
# ship compressed (.ko.xz, .ko.zst) are decompressed here, since busybox insmod may not.
set -euo pipefail

CACHE=${1:-${LABMM_QEMU_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/labmm/qemu}}
mkdir -p "$CACHE"
exec 9>"$CACHE/.lock"
flock 9

log() { printf 'fetch_kernel: %s\n' "$*" >&2; }

# The versioned package behind the metapackage, e.g. linux-image-6.1.0-58-amd64.
PKG=$(apt-cache depends linux-image-amd64 2>/dev/null |
      awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
if [ -z "$PKG" ]; then
  # No apt metadata for it: fall back to whatever kernel is already cached.
  DIR=$(ls -d "$CACHE"/linux-image-*/ 2>/dev/null | sort | tail -n 1 || true)
  [ -n "$DIR" ] && [ -f "$DIR/vmlinuz" ] && { echo "${DIR%/}"; exit 0; }
  log "cannot resolve linux-image-amd64's kernel package (apt-cache depends) and none cached"
  exit 1
fi

OUT="$CACHE/$PKG"
MODULES=(can can-raw can-dev vcan)
V4L2_ROOTS=(vivid)
if [ -f "$OUT/vmlinuz" ] && [ -f "$OUT/vcan.ko" ] && [ -f "$OUT/vivid.order" ]; then
  echo "$OUT"
  exit 0
fi

DEB=$(ls "$CACHE/${PKG}"_*.deb 2>/dev/null | head -n 1 || true)
if [ -z "$DEB" ]; then
  log "downloading $PKG (once; cached in $CACHE)"
  (cd "$CACHE" && apt-get download -q "$PKG" >&2)
  DEB=$(ls "$CACHE/${PKG}"_*.deb | head -n 1)
fi

TMP=$(mktemp -d "$CACHE/extract.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
# Only vmlinuz, the four CAN modules and the media subsystem (the package holds hundreds of MB
# of others).
dpkg-deb --fsys-tarfile "$DEB" | tar -x -C "$TMP" --wildcards './boot/vmlinuz-*' \
  '*/kernel/net/can/can.ko*' '*/kernel/net/can/can-raw.ko*' \
  '*/kernel/drivers/net/can/dev/can-dev.ko*' '*/kernel/drivers/net/can/vcan.ko*' \
  '*/kernel/drivers/media/*'
mkdir -p "$OUT.tmp"
cp "$TMP"/boot/vmlinuz-* "$OUT.tmp/vmlinuz"

# copy_module NAME: the module, decompressed, as $OUT.tmp/NAME.ko (module names treat - and _
# alike; the file may use either).
copy_module() {
  local m=$1 f
  f=$( (find "$TMP/lib/modules" "$TMP/usr/lib/modules" \( -name "$m.ko*" -o -name "${m//-/_}.ko*" \
        -o -name "${m//_/-}.ko*" \) 2>/dev/null || true) | head -n 1)
  [ -n "$f" ] || { log "module $m not found in $PKG"; exit 1; }
  case "$f" in
    *.ko.xz) xz -dc "$f" >"$OUT.tmp/$m.ko" ;;
    *.ko.zst) zstd -qdc "$f" >"$OUT.tmp/$m.ko" ;;
    *.ko.gz) gzip -dc "$f" >"$OUT.tmp/$m.ko" ;;
    *) cp "$f" "$OUT.tmp/$m.ko" ;;
  esac
}
for m in "${MODULES[@]}"; do copy_module "$m"; done

# depends_of NAME: the modules NAME needs, from its .modinfo (what depmod puts in modules.dep).
depends_of() {
  objcopy -O binary --only-section=.modinfo "$OUT.tmp/$1.ko" /dev/stdout |
    tr '\0' '\n' | sed -n 's/^depends=//p' | tr ',' ' '
}
# Depth-first, dependencies before their users, each module once.
declare -A SEEN=()
ORDER=()
visit() {
  local m=$1 d
  [ -n "${SEEN[$m]:-}" ] && return 0
  SEEN[$m]=1
  copy_module "$m"
  for d in $(depends_of "$m"); do visit "$d"; done
  ORDER+=("$m")
}
for m in "${V4L2_ROOTS[@]}"; do
  SEEN=()
  ORDER=()
  visit "$m"
  printf '%s\n' "${ORDER[@]}" >"$OUT.tmp/$m.order"
  log "$m needs: ${ORDER[*]}"
done
# File by file, by rename: a cache filled by an older version of this script (CAN modules only)
# gains the new files while a test that already resolved it may still be copying from it.
mkdir -p "$OUT"
for f in "$OUT.tmp"/*; do mv -f "$f" "$OUT/"; done
rmdir "$OUT.tmp"
echo "$OUT"
