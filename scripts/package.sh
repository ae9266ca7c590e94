#!/usr/bin/env bash
# The installable package, checked as its users would use it: `cmake --install` into a prefix
# and a small program of one's own built against it (examples/consumer), then the Debian
# package (cpack -G DEB) installed with dpkg, its `thicken` run and the same program built
# against /usr, and `import thicken` from both where the Python module is built. CI runs it.
# Removes the package again if it was not installed before.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
scripts/setup.sh
scripts/build.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sudo=""
[[ $(id -u) -ne 0 ]] && sudo=sudo

echo "package: cmake --install into $work/prefix"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S examples/consumer -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/consumer" > /dev/null
"$work/consumer/consumer" "$work/run-prefix"
python_check='import thicken; s = thicken.Scene.default(); print("package: import thicken", thicken.__version__, "from", thicken.__file__)'
# Where the build made the Python module, both installs must hold it.
python_built=0
compgen -G "$build_dir/python/thicken/_thicken*.so" > /dev/null && python_built=1
if [[ $python_built -eq 1 ]]; then
  (cd "$work" && PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c "$python_check")
fi

echo "package: cpack -G DEB"
(cd "$build_dir" && cpack -G DEB > "$work/cpack.log")
deb=$(ls -t "$build_dir"/thicken_*.deb | head -1)
dpkg-deb --field "$deb" Package Version Depends
was_installed=0
dpkg-query -W -f='${Status}' thicken 2>/dev/null | grep -q "install ok installed" && was_installed=1
$sudo dpkg -i "$deb" > /dev/null
/usr/bin/thicken --version
(cd "$work" && /usr/bin/thicken run -q --out run-deb > /dev/null && echo "package: /usr/bin/thicken ran the default scene")
cmake -S examples/consumer -B "$work/consumer-deb" > /dev/null
cmake --build "$work/consumer-deb" > /dev/null
"$work/consumer-deb/consumer" "$work/run-deb-consumer"
if [[ $python_built -eq 1 ]]; then
  (cd "$work" && /usr/bin/python3 -c "$python_check")
fi
[[ $was_installed -eq 1 ]] || $sudo dpkg -r thicken > /dev/null
echo "package: ok"
