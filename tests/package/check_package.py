#!/usr/bin/python3
"""Checks of creepkit as a CMake package and as a subproject (docs/cmake-package.md), run by ctest
(tests/package/CMakeLists.txt). Each consumer is configured and built in a fresh directory with the
compilers and generator of the creepkit build; creepkit itself is never rebuilt.

  install BUILD PREFIX
      cmake --install BUILD into an emptied PREFIX; the config, version and targets files, the headers,
      the libraries and the programs must be there.
  consumer PREFIX WORK TRAJECTORY FRAME_A FRAME_B CUTOFF
      builds examples/cpp against PREFIX, runs it on the trajectory, and compares its mean D² and number
      of valid fits with PREFIX/bin/creepkit-analyze on the same file, frames and neighbour cutoff.
  analysis-only PREFIX WORK
      builds tests/package/analysis_only (find_package COMPONENTS analysis) with HDF5, Boost and
      nlohmann_json hidden, and runs it (D² of synthetic fields against their exact values).
  subproject WORK (--io | --no-io)
      configures tests/package/subproject, which adds this source tree with add_subdirectory and checks
      at configure time that the parent's build type, flags and targets are left alone.
"""
import argparse
import csv
import pathlib
import shutil
import subprocess
import sys

SOURCE = pathlib.Path(__file__).resolve().parents[2]


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


def configure_and_build(args, source, work, defines):
    """A fresh configure + build of `source` in `work` with the creepkit build's toolchain."""
    if work.exists():
        shutil.rmtree(work)
    cmd = [args.cmake, "-S", source, "-B", work, "-G", args.generator,
           f"-DCMAKE_CXX_COMPILER={args.cxx}", f"-DCMAKE_C_COMPILER={args.cc}"]
    if args.launcher:
        cmd.append(f"-DCMAKE_CXX_COMPILER_LAUNCHER={args.launcher}")
    cmd += [f"-D{k}={v}" for k, v in defines.items()]
    run(cmd)
    run([args.cmake, "--build", work, "-j1"])


def check_install(args):
    prefix = pathlib.Path(args.prefix)
    if prefix.exists():
        shutil.rmtree(prefix)
    run([args.cmake, "--install", args.build, "--prefix", prefix])
    cmake_dirs = list(prefix.glob("lib*/cmake/creepkit"))
    if len(cmake_dirs) != 1:
        sys.exit(f"expected one <libdir>/cmake/creepkit under {prefix}, found {cmake_dirs}")
    libdir = cmake_dirs[0].parents[1]
    expected = [cmake_dirs[0] / f for f in ("creepkitConfig.cmake", "creepkitConfigVersion.cmake")]
    for component in ("types", "core", "analysis", "io"):
        expected += [cmake_dirs[0] / f"creepkit-{component}-targets.cmake", libdir / f"libcreepkit_{component}.a"]
    expected += [prefix / "include/creepkit" / h for h in (
        "version.hpp", "core/cell.hpp", "core/frame.hpp", "core/dynamics/backend.hpp",
        "analysis/affine_fit.hpp", "io/trajectory_reader.hpp")]
    expected += [prefix / "bin" / p for p in ("creepkit-analyze", "creepkit-creep", "creepkit-jam", "creepkit-study")]
    missing = [str(p) for p in expected if not p.exists()]
    if missing:
        sys.exit("not installed: " + ", ".join(missing))
    # The package must not point back into the source or build tree.
    for f in cmake_dirs[0].glob("*.cmake"):
        text = f.read_text()
        for tree in (str(SOURCE), str(pathlib.Path(args.build).resolve())):
            if tree in text:
                sys.exit(f"{f} names {tree}")
    print(f"installed {len(expected)} checked files under {prefix}")


def check_consumer(args):
    prefix, work = pathlib.Path(args.prefix), pathlib.Path(args.work)
    configure_and_build(args, SOURCE / "examples/cpp", work / "build",
                        {"CMAKE_PREFIX_PATH": prefix, "CMAKE_BUILD_TYPE": "Release"})
    out = run([work / "build/mean_d2", args.trajectory, args.frame_a, args.frame_b, args.cutoff],
              capture_output=True, text=True).stdout
    print(out, end="")
    fields = out.split()
    mean_d2, n_valid, n_grains = float(fields[1]), int(fields[3]), int(fields[5])

    tables = work / "analyze"
    run([prefix / "bin/creepkit-analyze", args.trajectory, "-o", work / "analyze.h5", "--csv", tables,
         "--pairs", "reference", "--reference", args.frame_a, "--neighbors", "cutoff", "--cutoff", args.cutoff,
         "--correlation", "none", "--quiet"])
    with open(tables / "pairs.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f)
                if int(r["frame_a"]) == int(args.frame_a) and int(r["frame_b"]) == int(args.frame_b)]
    if len(rows) != 1:
        sys.exit(f"creepkit-analyze wrote {len(rows)} rows for frames ({args.frame_a}, {args.frame_b})")
    ref_mean, ref_invalid = float(rows[0]["mean_D2"]), int(rows[0]["n_invalid"])
    print(f"creepkit-analyze: mean_D2 {ref_mean!r}, n_invalid {ref_invalid}")
    if not ref_mean > 0.0:
        sys.exit("the reference mean D² is not positive: the trajectory does not test the fit")
    if n_grains - n_valid != ref_invalid:
        sys.exit(f"invalid fits: consumer {n_grains - n_valid}, creepkit-analyze {ref_invalid}")
    rel = abs(mean_d2 - ref_mean) / ref_mean
    if rel > 1e-13:
        sys.exit(f"mean D²: consumer {mean_d2!r}, creepkit-analyze {ref_mean!r}, relative difference {rel:.3g}")
    print(f"mean D² agrees to {rel:.3g} relative")


def check_analysis_only(args):
    work = pathlib.Path(args.work)
    hidden = {f"CMAKE_DISABLE_FIND_PACKAGE_{p}": "ON" for p in ("HDF5", "Boost", "nlohmann_json")}
    configure_and_build(args, SOURCE / "tests/package/analysis_only", work / "build",
                        {"CMAKE_PREFIX_PATH": args.prefix, "CMAKE_BUILD_TYPE": "Release", **hidden})
    run([work / "build/affine_field_d2"])


def check_subproject(args):
    work = pathlib.Path(args.work) / ("io" if args.io else "no-io")
    if work.exists():
        shutil.rmtree(work)
    cmd = [args.cmake, "--no-warn-unused-cli", "-S", SOURCE / "tests/package/subproject", "-B", work,
           "-G", args.generator, f"-DCMAKE_CXX_COMPILER={args.cxx}", f"-DCMAKE_C_COMPILER={args.cc}",
           f"-DCREEPKIT_SOURCE_DIR={SOURCE}", f"-DPARENT_USES_IO={'ON' if args.io else 'OFF'}"]
    if not args.io:
        cmd += ["-DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON", "-DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON"]
    run(cmd)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cmake", default="cmake")
    p.add_argument("--generator", default="Ninja")
    p.add_argument("--cxx", default="c++")
    p.add_argument("--cc", default="cc")
    p.add_argument("--launcher", default="")
    sub = p.add_subparsers(dest="check", required=True)
    s = sub.add_parser("install")
    s.add_argument("build")
    s.add_argument("prefix")
    s = sub.add_parser("consumer")
    for a in ("prefix", "work", "trajectory", "frame_a", "frame_b", "cutoff"):
        s.add_argument(a)
    s = sub.add_parser("analysis-only")
    s.add_argument("prefix")
    s.add_argument("work")
    s = sub.add_parser("subproject")
    s.add_argument("work")
    s.add_argument("--io", action=argparse.BooleanOptionalAction, required=True)
    args = p.parse_args()
    {"install": check_install, "consumer": check_consumer, "analysis-only": check_analysis_only,
     "subproject": check_subproject}[args.check](args)


if __name__ == "__main__":
    main()
