#!/usr/bin/env bash
# Builds bench/native/pinocchio_timings.cpp against the pip-installed Pinocchio (`pin`, a cmeel
# wheel) and prints the path of the binary.
#
#   bench/native/build.sh [OUT_DIR] [extra g++ flags...]
#
# OUT_DIR defaults to $CARGO_TARGET_DIR/pinocchio-native (or target/pinocchio-native).
# Environment: PYTHON (default python3), CXX (default g++).
#
# Optimisation policy = the Rust release profile's: -O3, no -march=native (Rust builds for the
# baseline x86-64 target with opt-level 3), -DNDEBUG (no Eigen/Pinocchio asserts; Rust release
# keeps only its bounds checks). Pinocchio's algorithms are templates instantiated from the
# headers in this translation unit, so they are compiled with exactly these flags; only the URDF
# parser (libpinocchio_parsers.so, urdfdom) comes prebuilt. Pass
# -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION as an extra flag to time the wheel's prebuilt
# instantiations in libpinocchio_default.so instead.
#
# Needs, besides `pin`: `cmeel-eigen` (Eigen headers; the wheel's eigenpy was built against
# cmeel-eigen >= 3.4.1) and `cmeel-urdfdom-headers` (urdf_model/*.h, headers 3.x as the wheel's
# PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out_dir="${1:-${CARGO_TARGET_DIR:-$repo/target}/pinocchio-native}"
shift || true
python="${PYTHON:-python3}"
cxx="${CXX:-g++}"

prefix="$("$python" - <<'EOF'
import pathlib
import sys

try:
    import pinocchio
except ImportError as exc:
    sys.exit(f"cannot import pinocchio (pip install pin): {exc}")
path = pathlib.Path(pinocchio.__file__).resolve()
for parent in path.parents:
    if parent.name == "cmeel.prefix":
        print(parent)
        break
else:
    sys.exit(f"pinocchio at {path} is not inside a cmeel.prefix (expected the pip wheel `pin`)")
EOF
)"

for header in eigen3/Eigen/Core pinocchio/config.hpp urdfdom_headers/urdf_model/model.h; do
    if [[ ! -e "$prefix/include/$header" ]]; then
        echo "build.sh: missing $prefix/include/$header" >&2
        echo "  (pip install cmeel-eigen cmeel-urdfdom-headers, matching the pin wheel)" >&2
        exit 1
    fi
done
for lib in libpinocchio_default.so libpinocchio_parsers.so; do
    if [[ ! -e "$prefix/lib/$lib" ]]; then
        echo "build.sh: missing $prefix/lib/$lib" >&2
        exit 1
    fi
done

mkdir -p "$out_dir"
binary="$out_dir/pinocchio_timings"
flags=(
    -std=c++17 -O3 -DNDEBUG -g
    # the interface definitions of the pinocchio::pinocchio_headers / pinocchio_parsers CMake
    # targets (the boost::variant of joint models must match the prebuilt libraries)
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0
    -isystem "$prefix/include/eigen3" -isystem "$prefix/include"
    -isystem "$prefix/include/urdfdom_headers" -isystem "$prefix/include/urdfdom"
    "$@"
)
"$cxx" "${flags[@]}" "$here/pinocchio_timings.cpp" -o "$binary" \
    -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
    -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -lboost_filesystem -lboost_serialization
echo "$binary"
