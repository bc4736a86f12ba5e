#!/usr/bin/env bash
# Install the peer noise libraries that benchmarks/peers.py compares texlib against.
#
#   PIP="/path/to/venv/bin/pip" bash benchmarks/setup_peers.sh
#
# PIP: the pip command to use (default: "$PYTHON -m pip"); PYTHON: the interpreter used for
# the final import check (default: the python next to $PIP if there is one, else "python").
# A peer that fails to build or install is reported and skipped; the script still exits 0
# so that the benchmarks run with whatever peers are there. Only PyPI is needed.
set -euo pipefail

if [[ -z "${PYTHON:-}" ]]; then
    PYTHON=python
    if [[ -n "${PIP:-}" && "${PIP}" == */* ]]; then
        pip_dir=$(dirname "${PIP%% *}")
        [[ -x "$pip_dir/python" ]] && PYTHON="$pip_dir/python"
    fi
fi
read -r -a PIP_CMD <<< "${PIP:-$PYTHON -m pip}"

failed=()

install() {
    # install NAME PIP_ARGS...: run pip, warn and record NAME on failure.
    local name=$1
    shift
    echo "== installing $name: ${PIP_CMD[*]} install $*"
    if ! "${PIP_CMD[@]}" install "$@"; then
        echo "WARNING: $name failed to install; its benchmarks will be skipped" >&2
        failed+=("$name")
    fi
}

# Build tools for pyfastnoisesimd's setup.py: it needs numpy at build time and a setuptools
# with bdist_wheel (>= 70.1; older ones need the separate `wheel` package). Its build also
# needs a C++ compiler (g++), and picks the best of SSE2/SSE4.1/AVX2/AVX-512 at run time.
install build-tools "setuptools>=70.1" wheel numpy
# FastNoiseSIMD: no wheels on PyPI; build from the sdist against the installed numpy.
install pyfastnoisesimd --no-build-isolation "pyfastnoisesimd==0.4.2"
# FastNoise Lite (Cython wheels).
install pyfastnoiselite pyfastnoiselite
# OpenSimplex; numba makes its array functions usable (pure-Python loops without it).
install opensimplex opensimplex numba
# libvips through pyvips, with the self-contained libvips from pyvips-binary.
install pyvips "pyvips[binary]"

if ((${#failed[@]})); then
    echo "WARNING: not installed: ${failed[*]}" >&2
fi

# What imports, as peers.py sees it (prints versions and why any peer is skipped).
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if ! "$PYTHON" "$here/peers.py" --list; then
    echo "WARNING: $PYTHON $here/peers.py --list failed" >&2
fi
