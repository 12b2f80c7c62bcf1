#!/usr/bin/env bash
# Makes `import volvis` work in Debian's python3 (/usr/bin/python3) without installing a
# copy: writes volvis.pth, naming the package the build assembles in build/python (or in
# $VOLVIS_BUILD/python), into python3's site-packages: as root the system-wide
# /usr/local/lib/python3.X/dist-packages, otherwise the user's ~/.local/lib/python3.X/
# site-packages. Run again after moving the checkout; delete the file to undo.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${VOLVIS_PYTHON_EXECUTABLE:-/usr/bin/python3}
package="$(pwd)/${VOLVIS_BUILD:-build}/python"
if [ "$(id -u)" -eq 0 ]; then
  site=$("$python" -c 'import sysconfig; print(sysconfig.get_path("purelib"))')
else
  site=$("$python" -m site --user-site)
fi
mkdir -p "$site"
echo "$package" >"$site/volvis.pth"
"$python" -c 'import volvis' || {
  echo "install-python-path.sh: $python cannot import volvis from $package" >&2
  exit 1
}
echo "$python imports volvis from $package (via $site/volvis.pth)"
