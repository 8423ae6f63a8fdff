#!/bin/bash
# A release check by hand (not a ctest test: it takes minutes and needs the Debian archive):
# `apt-get install ./castaway_*.deb` on a fresh Debian 12 gives the castaway command, the
# libraries, their headers, the CMake package, castaway.pc and the Python module.
#
# It debootstraps a minimal bookworm (variant minbase) from this machine's Debian mirror into a
# scratch root, installs the package there with apt-get as a user would (Recommends as apt's
# default), and from inside that chroot: runs `castaway --version`, flies the paper's scenario
# with `castaway run` (P_300 = 0.925 in summary.json), runs it from Debian's /usr/bin/python3
# (import castaway), then installs cmake, g++ and pkg-config and builds tests/install_consumer
# against /usr twice: with find_package(castaway) and with `pkg-config --cflags --libs castaway`.
# It prints each phase's time and the download sizes apt reported, and ends with the checks that
# failed (exit status 1) or none (0). docs/packaging.md says how it went last time.
#
# Usage: tools/fresh-debian-install.sh [--no-install-recommends] [--new-base] [DEB] [ROOT]
#   DEB   the package (default: the one build/castaway_*_amd64.deb of this source tree)
#   ROOT  a scratch folder the script owns (default /var/tmp/castaway-fresh-debian). It must not
#         exist, or hold the marker file the script wrote when it made it; anything else is
#         refused and nothing in it is touched. ROOT/base is the debootstrapped system, made once
#         and kept (--new-base makes it again); each run copies it to ROOT/chroot, a fresh system,
#         and works there. ROOT/logs holds every command's output. ROOT stays after the run (for
#         the next one, or a look inside): remove it with rm -rf once no run is going on.
#   --no-install-recommends  install the package with it (apt-get's summary for the other way is
#         printed either way, without installing)
# Environment: MIRROR, SECURITY_MIRROR override the mirrors read from /etc/apt/sources.list*.
# Needs: root, debootstrap (apt-get install debootstrap), mount, chroot, the Debian archive.
set -euo pipefail

usage() { sed -n '15,28s/^# \{0,1\}//p' "$0"; }
die() { echo "fresh-debian-install: $*" >&2; exit 2; }

recommends=default
new_base=no
args=()
for a in "$@"; do
  case "$a" in
    --no-install-recommends) recommends=none ;;
    --new-base) new_base=yes ;;
    -h | --help) usage; exit 0 ;;
    -*) usage >&2; die "unknown option $a" ;;
    *) args+=("$a") ;;
  esac
done
((${#args[@]} <= 2)) || { usage >&2; die "at most two arguments: DEB and ROOT"; }

here=$(cd "$(dirname "$0")/.." && pwd)
consumer_src=$here/tests/install_consumer
[[ -f $consumer_src/CMakeLists.txt ]] || die "no outside project at $consumer_src"

if ((${#args[@]} >= 1)); then
  deb=${args[0]}
else
  shopt -s nullglob
  debs=("$here"/build/castaway_*_amd64.deb)
  shopt -u nullglob
  ((${#debs[@]} == 1)) || die "give the package: ${#debs[@]} build/castaway_*_amd64.deb in $here"
  deb=${debs[0]}
fi
[[ -f $deb ]] || die "no package $deb"
deb=$(realpath "$deb")
deb_name=$(basename "$deb")
deb_version=$(dpkg-deb --field "$deb" Version) || die "$deb is not a Debian package"

root=$(realpath -m "${args[1]:-/var/tmp/castaway-fresh-debian}")
[[ $root =~ ^/[A-Za-z0-9._/+-]+$ ]] || die "ROOT '$root': letters, digits, . _ - + and / only"
[[ $root != / ]] || die "ROOT / refused"
marker=$root/.castaway-fresh-debian-root
marker_text="made by castaway's tools/fresh-debian-install.sh: a scratch Debian root it may remove"
if [[ -e $root || -L $root ]]; then
  [[ -d $root && ! -L $root && -f $marker ]] && [[ $(cat "$marker") == "$marker_text" ]] ||
    die "ROOT $root exists and was not made by this script (no $marker): refused, nothing touched"
fi

((EUID == 0)) || die "run it as root (debootstrap, mount and chroot need it)"
command -v debootstrap >/dev/null || die "no debootstrap: apt-get install debootstrap"

# This machine's Debian mirrors: the first URIs of a bookworm suite, and of bookworm-security.
mirror_for() { # suite regex -> URI, from deb822 .sources and one-line .list files
  local re=$1 f
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] || continue
    awk -v re="$re" '
      function flush() { if (uris != "" && types ~ /(^| )deb( |$)/ && suites ~ re && !done) {
                           split(uris, u, " "); print u[1]; done = 1 }
                         uris = ""; suites = ""; types = "" }
      /^[ \t]*$/ { flush(); next }
      /^[ \t]*#/ { next }
      tolower($1) == "uris:"   { $1 = ""; uris = $0 }
      tolower($1) == "suites:" { $1 = ""; suites = $0 " " }
      tolower($1) == "types:"  { $1 = ""; types = $0 " " }
      END { flush() }' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -f $f ]] || continue
    awk -v re="$re" '$1 == "deb" { i = 2; if ($2 ~ /^\[/) while ($i !~ /\]$/) i++; if ($2 ~ /^\[/) i++;
                                   if ((" " $(i + 1) " ") ~ re) print $i }' "$f"
  done
}
mirror=${MIRROR:-$(mirror_for ' bookworm ' | head -n 1)}
security_mirror=${SECURITY_MIRROR:-$(mirror_for ' bookworm-security ' | head -n 1)}
[[ -n $mirror ]] || die "no bookworm mirror in /etc/apt/sources.list*: set MIRROR"
security_mirror=${security_mirror:-http://security.debian.org/debian-security}

base=$root/base
chroot_dir=$root/chroot
logs=$root/logs

# Every mount under ROOT (deepest first): the ones this script made, and any debootstrap left.
mounts_under_root() {
  awk -v r="$root/" 'index($2, r) == 1 { print $2 }' /proc/self/mounts | sort -r
}
unmount_all() {
  local m
  for m in $(mounts_under_root); do
    umount "$m" 2>/dev/null || { echo "umount $m failed: detaching it (umount -l)" >&2; umount -l "$m"; }
  done
  [[ -z $(mounts_under_root) ]] || echo "fresh-debian-install: still mounted under $root: $(mounts_under_root | tr '\n' ' ')" >&2
}
trap unmount_all EXIT
trap 'echo "fresh-debian-install: interrupted" >&2; exit 130' INT TERM

remove_tree() { # a folder of ROOT, once nothing is mounted in it; never another file system
  unmount_all
  [[ -z $(mounts_under_root) ]] || die "something is still mounted under $root: not removing $1"
  rm -rf --one-file-system "$1"
}

now() { date +%s.%N; }
phase_names=()
phase_times=()
phase_start=0
begin() { echo; echo "== $1"; phase_names+=("$1"); phase_start=$(now); }
end() { phase_times+=("$(awk -v a="$phase_start" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')");
        echo "   (${phase_times[-1]} s)"; }
failures=()
fail() { echo "FAILED: $*" >&2; failures+=("$*"); }

# Run a bash script inside the chroot with a clean environment (as a root login would have),
# its output to a log; the log's tail is shown when it fails.
in_root() { # log-name script [quiet]
  local log=$logs/$1.log
  if env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
       LANG=C.UTF-8 TERM=dumb DEBIAN_FRONTEND=noninteractive \
       chroot "$chroot_dir" /bin/bash -ec "$2" >"$log" 2>&1; then
    return 0
  else
    local rc=$?
    [[ ${3:-} == quiet ]] && return $rc
    echo "   --- the end of $log:" >&2
    tail -n 25 "$log" | sed 's/^/   | /' >&2
    return $rc
  fi
}
# What apt-get said it would fetch and add, from a log.
apt_summary() {
  grep -E '^[0-9]+ upgraded, [0-9]+ newly installed|^Need to get|^After this operation' "$1" |
    sed 's/^/   apt: /' || true
}

echo "castaway fresh Debian 12 check: $deb_name (version $deb_version)"
echo "root $root, mirror $mirror, security $security_mirror, Recommends: $recommends"
echo "this machine: $(. /etc/os-release && echo "$PRETTY_NAME"), $(nproc) cores, $(date -u '+%F %T UTC')"

if [[ ! -e $root ]]; then
  mkdir -p "$root"
  echo "$marker_text" >"$marker"
fi
mkdir -p "$logs"

# 1. The Debian system: debootstrapped once into ROOT/base, copied afresh to ROOT/chroot.
if [[ $new_base == yes || ! -f $root/base.complete ]]; then
  begin "debootstrap --variant=minbase bookworm ($mirror)"
  rm -f "$root/base.complete"
  [[ ! -e $base ]] || remove_tree "$base"
  debootstrap --variant=minbase bookworm "$base" "$mirror" >"$logs/debootstrap.log" 2>&1 || {
    tail -n 25 "$logs/debootstrap.log" >&2; die "debootstrap failed: $logs/debootstrap.log"; }
  unmount_all
  date -u '+%F %T UTC' >"$root/base.complete"
  end
else
  echo; echo "== the debootstrapped bookworm of $(cat "$root/base.complete") ($base) is reused (--new-base makes it again)"
fi

begin "a fresh copy of it as $chroot_dir, /proc /sys /dev mounted"
[[ ! -e $chroot_dir ]] || remove_tree "$chroot_dir"
cp -a "$base" "$chroot_dir"
# The sources of a Debian 12 installed from this mirror (as this machine has): bookworm,
# bookworm-updates and bookworm-security; debootstrap wrote bookworm alone.
rm -f "$chroot_dir/etc/apt/sources.list"
cat >"$chroot_dir/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security_mirror
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cp -L /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
cp "$deb" "$chroot_dir/tmp/$deb_name"
chmod 644 "$chroot_dir/tmp/$deb_name"
cp -r "$consumer_src" "$chroot_dir/tmp/install_consumer"
mount -t proc proc "$chroot_dir/proc"
mount -t sysfs sysfs "$chroot_dir/sys"
mount --bind /dev "$chroot_dir/dev"
mount --bind /dev/pts "$chroot_dir/dev/pts"
in_root os-release 'test ! -e /usr/bin/python3 || { echo "python3 already there"; exit 1; }
                    test ! -e /usr/bin/castaway; . /etc/os-release; echo "$PRETTY_NAME"; dpkg-query -f . -W | wc -c' ||
  die "the fresh root is not a bare Debian 12: $logs/os-release.log"
echo "   $(head -n 1 "$logs/os-release.log"), $(tail -n 1 "$logs/os-release.log") packages"
end

begin "apt-get update"
in_root apt-update 'apt-get update' || die "apt-get update failed in the fresh root"
end

# 2. The package, as a user installs it.
other=$([[ $recommends == default ]] && echo --no-install-recommends || echo --install-recommends)
in_root apt-other "cd /tmp && apt-get install --assume-no $other ./$deb_name" quiet || true
if [[ $recommends == default ]]; then install_opts=""; else install_opts=--no-install-recommends; fi
begin "apt-get install -y $install_opts ./$deb_name"
if ! in_root apt-install "cd /tmp && apt-get install -y $install_opts ./$deb_name"; then
  apt_summary "$logs/apt-install.log"
  fail "apt-get install ./$deb_name: see $logs/apt-install.log"
  echo; echo "FAILED: the package does not install on a fresh Debian 12; nothing else checked." >&2
  exit 1
fi
apt_summary "$logs/apt-install.log"
echo "   with $other instead (not installed):"
apt_summary "$logs/apt-other.log"
in_root new-packages 'dpkg-query -f "\${Package}\n" -W | wc -l'
echo "   $(tail -n 1 "$logs/new-packages.log") packages installed in all"
end

# 3. What the package put in place, and the command.
begin "checks: the files, castaway --version, castaway run, python3 import castaway"
for path in /usr/bin/castaway /usr/include/castaway/core/mission.hpp /usr/lib/libcastaway_core.a \
            /usr/lib/libcastaway_geo.a /usr/lib/libcastaway_report.a /usr/lib/libcastaway_scenario.a \
            /usr/lib/cmake/castaway/castawayConfig.cmake /usr/lib/pkgconfig/castaway.pc \
            /usr/lib/python3/dist-packages/castaway/__init__.py; do
  [[ -e $chroot_dir$path ]] || fail "the package installed no $path"
done
if in_root version 'castaway --version'; then
  grep -q -F "$deb_version" "$logs/version.log" ||
    fail "castaway --version says '$(cat "$logs/version.log")', not the package's version $deb_version"
  echo "   castaway --version: $(cat "$logs/version.log")"
else
  fail "castaway --version (exit status $?): see $logs/version.log"
fi
if in_root run 'cd /root && rm -rf paper && castaway run --quiet --out paper && ls paper'; then
  # Read here (the fresh root need not have a python3 of its own yet).
  pod=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["result"]["final_cumulative_pod"])' \
          "$chroot_dir/root/paper/summary.json" 2>&1) || true
  if [[ -n $pod ]] && awk -v p="$pod" 'BEGIN { exit !(p > 0.92 && p < 0.93) }'; then
    echo "   castaway run: result.final_cumulative_pod = $pod; $(grep -c '\.png$' "$logs/run.log") figures"
  else
    fail "castaway run: result.final_cumulative_pod = '$pod' in /root/paper/summary.json, not 0.925"
  fi
else
  fail "castaway run --out /root/paper: see $logs/run.log"
fi
py='import castaway; r = castaway.run(castaway.paper_scenario()); print(castaway.__file__); print(r.cumulative_pod[-1])'
if [[ ! -x $chroot_dir/usr/bin/python3 ]]; then
  fail "no /usr/bin/python3 after installing the package (python3 is not among its dependencies)"
elif in_root python "/usr/bin/python3 -c '$py'"; then
  pod=$(tail -n 1 "$logs/python.log")
  if awk -v p="$pod" 'BEGIN { exit !(p > 0.92 && p < 0.93) }' &&
     grep -q -x /usr/lib/python3/dist-packages/castaway/__init__.py "$logs/python.log"; then
    echo "   /usr/bin/python3: $(head -n 1 "$logs/python.log"), cumulative_pod[-1] = $pod"
  else
    fail "/usr/bin/python3 -c '$py' gave: $(cat "$logs/python.log")"
  fi
else
  fail "/usr/bin/python3 -c 'import castaway ...': see $logs/python.log"
fi
end

# 4. The outside project, with the tools a user installs to build against the package.
begin "apt-get install -y cmake g++ pkg-config"
if in_root apt-tools 'apt-get install -y cmake g++ pkg-config'; then
  apt_summary "$logs/apt-tools.log"
  end
  begin "the outside project with find_package(castaway): cmake, build, run"
  if in_root consumer-cmake 'cd /tmp/install_consumer && rm -rf build &&
                             cmake -S . -B build -DCMAKE_BUILD_TYPE=Release &&
                             cmake --build build -j "$(nproc)" &&
                             ./build/consumer_scenario && ./build/consumer_core'; then
    echo "   $(grep -m 1 'castaway .* from' "$logs/consumer-cmake.log" | sed 's/^-- //'); consumer_scenario and consumer_core exit 0"
  else
    fail "the outside project with find_package(castaway): see $logs/consumer-cmake.log"
  fi
  end
  begin "the outside project with pkg-config: g++ -std=c++20 core.cpp \$(pkg-config --cflags --libs castaway)"
  if in_root consumer-pkg-config 'cd /tmp/install_consumer && pkg-config --modversion castaway &&
                                  flags=$(pkg-config --cflags --libs castaway) && echo "$flags" &&
                                  g++ -std=c++20 -O1 core.cpp -o pc_core $flags && ./pc_core'; then
    echo "   pkg-config --cflags --libs castaway: $(sed -n 2p "$logs/consumer-pkg-config.log"); $(tail -n 1 "$logs/consumer-pkg-config.log"), exit 0"
  else
    fail "the outside project with pkg-config: see $logs/consumer-pkg-config.log"
  fi
  end
else
  fail "apt-get install cmake g++ pkg-config: see $logs/apt-tools.log"
  end
fi

echo
echo "== phases (seconds)"
for i in "${!phase_names[@]}"; do printf '%8s  %s\n' "${phase_times[i]:-?}" "${phase_names[i]}"; done
echo "logs: $logs"
if ((${#failures[@]})); then
  echo; echo "${#failures[@]} checks FAILED:" >&2
  printf '  - %s\n' "${failures[@]}" >&2
  exit 1
fi
echo; echo "all checks passed: $deb_name installs and works on a fresh Debian 12"
