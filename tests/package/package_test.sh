#!/usr/bin/env bash
# Builds the Debian package, unpacks it into a scratch root (dpkg -x) and runs the installed Heft
# from there with a scratch HOME: `heft --version`, `heft paths`, `heft demo`. Fails on the first
# thing that is missing or wrong.
# usage: package_test.sh BUILD_DIR SOURCE_DIR VERSION
set -euo pipefail
build=$1 source=$2 version=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "package test: FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack"; }
deb="$work/out/heft_${version}_amd64.deb"
[ -f "$deb" ] || fail "expected $deb; cpack made: $(ls "$work/out")"

depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libqt6core6 libqt6widgets6 libopencv-core libopencv-features2d libvtk9 libsqlite3-0 libstdc++6; do
  [[ $depends == *"$lib"* ]] || fail "Depends lacks $lib"
done

root="$work/root"
dpkg -x "$deb" "$root"
for f in usr/bin/heft usr/share/heft/scenes/default.yml usr/share/heft/parameters.json \
         usr/share/applications/io.github.heft.Heft.desktop usr/share/metainfo/io.github.heft.Heft.metainfo.xml \
         usr/share/icons/hicolor/scalable/apps/heft.svg usr/share/man/man1/heft.1.gz; do
  [ -s "$root/$f" ] || fail "the package lacks $f"
done
zcat "$root/usr/share/man/man1/heft.1.gz" | grep -q '^\.TH HEFT' || fail "the man page has no .TH header"
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$root/usr/share/applications/io.github.heft.Heft.desktop" || fail "desktop entry invalid"
fi
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net "$root/usr/share/metainfo/io.github.heft.Heft.metainfo.xml" || fail "metainfo invalid"
fi

# Run the installed copy as a user would: a fresh HOME, no HEFT_RESOURCES, from an unrelated folder.
mkdir -p "$work/home" "$work/run"
cd "$work/run"
run() { env -i PATH=/usr/bin:/bin HOME="$work/home" "$root/usr/bin/heft" "$@"; }

run --version | tee "$work/version.txt"
head -1 "$work/version.txt" | grep -Eq "^heft $version \(.+\)$" || fail "--version's first line"
for lib in Qt OpenCV VTK PCL SQLite; do grep -Eq "^  $lib +[0-9]" "$work/version.txt" || fail "--version lacks $lib"; done

run paths --json "$work/paths.json"
cat "$work/paths.json"
grep -q "\"default_scene\": \"$root/usr/share/heft/scenes/default.yml\"" "$work/paths.json" ||
  fail "the installed heft does not take its scene from its own prefix"
grep -q "$source" "$work/paths.json" && fail "the installed heft looks into the source tree $source"
grep -q "\"databases\": \"$work/home/.local/share/heft/databases\"" "$work/paths.json" || fail "databases not under XDG data"
grep -q "\"settings\": \"$work/home/.config/heft/heft.conf\"" "$work/paths.json" || fail "settings not under XDG config"

run demo --frames 3 --json "$work/demo.json" | tail -3
grep -q '"frames"' "$work/demo.json" || fail "demo wrote no frames"
# The window from the installed copy, under Xvfb where the suite has it: a preview and a screenshot.
with_xvfb="$(cd "$(dirname "$0")/../support" && pwd)/with_xvfb.sh"
if command -v Xvfb >/dev/null; then
  printf 'preview 1\nscreenshot installed\nquit\n' >"$work/gui.script"
  env -i PATH=/usr/bin:/bin HOME="$work/home" "$with_xvfb" 1280x1024 \
    "$root/usr/bin/heft" gui --script "$work/gui.script" --screenshot "$work/shots" || fail "the installed window"
  ls "$work/shots"/installed*.png >/dev/null || fail "the installed window saved no screenshot"
fi
echo "package test: OK ($deb, $(du -h "$deb" | cut -f1))"
