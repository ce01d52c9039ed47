#!/usr/bin/env bash
# After `make install`: makes `python3 -c "import fling"` work. The module is built for Debian's /usr/bin/python3
# and installed into its dist-packages under PREFIX. When the `python3` first on PATH is another interpreter
# of the same version (pyenv, a venv), it gets a .pth file naming that folder and Debian's own dist-packages
# (numpy), which its ABI can load; an interpreter of another version is told what to use instead.
set -euo pipefail
prefix=$1
debian=/usr/bin/python3
version=$($debian -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
site="$prefix/lib/python$version/dist-packages"
if python3 -c "import fling" 2> /dev/null; then exit 0; fi
other=$(command -v python3 || true)
if [ -z "$other" ] || [ "$(readlink -f "$other")" = "$(readlink -f $debian)" ]; then
  echo "install: warning: $debian cannot import fling from $site" >&2
  exit 0
fi
other_version=$(python3 -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
if [ "$other_version" != "$version" ]; then
  echo "install: the python3 on PATH ($other, $other_version) is not Debian's $version: use $debian for fling" >&2
  exit 0
fi
target=$(python3 -c 'import site; print(site.getsitepackages()[0])')
printf '%s\n%s\n' "$site" "/usr/lib/python3/dist-packages" > "$target/fling-debian.pth"
echo "install: $other ($other_version) finds fling and Debian's numpy through $target/fling-debian.pth"
python3 -c "import fling"
