#!/usr/bin/env bash
# Tessera's one entry point for a fresh Debian 12 machine (run as root):
#   tools/bootstrap.sh render   install the product's packages, build `tessera` only,
#                               render the default scene
#   tools/bootstrap.sh test     install packages (and, if PyPI answers, FLIP), build,
#                               run the whole test suite and a smoke run of the fuzzers
#   tools/bootstrap.sh flip     optional: NVIDIA's FLIP (PyPI flip-evaluator) in .venv,
#                               for the `flip` stat of renders with a reference
# .ci/run calls the `test` mode, so CI proves the install steps too.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-render}"

# What `tessera` needs to build and run (OpenMPI for `render --mpi`: the
# build uses MPI when it finds it), and what the test suite adds
# (GoogleTest, Embree for the traversal benchmark's comparison, the plot
# scripts' matplotlib and numpy, curl for the server tests, Chromium and
# Selenium for the web page's browser test, openssl for the TLS test's
# certificate, clang and its libFuzzer runtime for the fuzz targets' smoke run).
PRODUCT_PACKAGES=(cmake ninja-build g++ pkg-config
  libtbb-dev libglm-dev libtinygltf-dev libopenimageio-dev openimageio-tools
  libcpp-httplib-dev nlohmann-json3-dev libsqlite3-dev libssl-dev python3
  libopenmpi-dev openmpi-bin)
TEST_PACKAGES=(libgtest-dev libembree-dev python3-matplotlib python3-numpy curl
  chromium chromium-driver python3-selenium openssl clang libclang-rt-14-dev)

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "bootstrap: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

configure() {  # configure DIR [cmake args...]
  local dir="$1"; shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}

install_flip() {
  PACKAGES=(python3-venv)
  install_packages
  # --system-site-packages: the venv keeps Debian's numpy and matplotlib.
  /usr/bin/python3 -m venv --system-site-packages .venv
  .venv/bin/pip install --quiet --timeout 20 --retries 1 flip-evaluator==1.7
  .venv/bin/python3 -c "import flip_evaluator; print('bootstrap: flip-evaluator ready in .venv')"
}

case "$mode" in
  render)
    PACKAGES=("${PRODUCT_PACKAGES[@]}")
    install_packages
    configure build
    cmake --build build --target tessera --parallel "$(nproc)"
    ./build/tools/tessera render scenes/cornell-bunny.gltf -o cornell-bunny.exr --stats cornell-bunny.json
    ;;
  test)
    PACKAGES=("${PRODUCT_PACKAGES[@]}" "${TEST_PACKAGES[@]}")
    install_packages
    # FLIP is optional: without PyPI the FLIP tests check the "not installed" note instead.
    [[ -x .venv/bin/python3 ]] && .venv/bin/python3 -c "import flip_evaluator" 2>/dev/null ||
      (install_flip) || echo "bootstrap: flip-evaluator not installed (no PyPI?); FLIP tests check its absence"
    configure build -DTESSERA_BUILD_TESTS=ON
    cmake --build build --parallel "$(nproc)"
    ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900
    # Each fuzz target for a few seconds over its seeds and regression inputs.
    tools/fuzz.sh 10
    ;;
  flip)
    install_flip
    ;;
  *)
    echo "usage: tools/bootstrap.sh render|test|flip" >&2
    exit 2
    ;;
esac
