# lib.sh - what the scripts share; sourced (from the repository's top directory) by
# setup.sh, robustness.sh, browser_test.sh, slurm_test.sh and parallel_test.sh: the
# Debian packages jibsim builds and is tested with, and how a script gets the packages
# it needs.

# the build dependencies, all from Debian 12's archive
jibsim_build_packages=(g++ cmake make libeigen3-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev
                       libcli11-dev libfmt-dev libgtest-dev libbenchmark-dev libnlopt-cxx-dev
                       gnuplot-nox fonts-dejavu-core zlib1g-dev  # reports: figures, their font, PNG checks
                       pybind11-dev python3-dev python3-numpy python3-venv  # the Python module, its .venv
                       python3-setuptools python3-wheel  # pip install . (pyproject.toml, setup.py)
                       python3-pandas python3-matplotlib  # Result.to_pandas, sweeps as DataFrames, examples/python
                       python3-sympy)  # tests/sympy: the symbolic derivation of the slewing crane's equations

# the cluster paths of docs/STUDIES.md §1.1-1.2, run by scripts/slurm_test.sh and
# scripts/parallel_test.sh: a one-host Slurm (its daemons, munge) and GNU parallel
jibsim_cluster_packages=(slurm-wlm munge parallel python3)

# require_packages WHO PACKAGE...: installs those of the Debian packages that are not
# installed, with apt-get when run as root; as another user, names the missing ones
# (WHO: ...) and exits 1. Returns at once when all are installed, so a user who has
# them needs no root.
require_packages() {
  local who=$1 p
  shift
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "$who: missing packages: ${missing[*]} (run as root, or install them)" >&2
    exit 1
  fi
  echo "$who: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}
