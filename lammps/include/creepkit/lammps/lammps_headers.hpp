#pragma once
// The LAMMPS headers creepkit's styles use, made to compile against Debian 12's liblammps-dev (LAMMPS
// 20220106, "29 Sep 2021 - Update 2"). Include this file, never the LAMMPS headers directly.
//
// Debian's liblammps0 carries its own copy of fmt (namespace fmt::v7_lmp) but ships no fmt headers; its
// headers include <fmt/format.h>, which is Debian's fmt 9 (libfmt-dev). fmt 9 no longer has
// fmt::make_args_checked, which the variadic templates Error::all/one/warning/message and
// utils::logmesg name. Those templates are only parsed here, never instantiated: a call would pass
// fmt 9 types to functions compiled with fmt 7 and could not link. The shim below declares the name so
// that the headers parse, and makes any instantiation a compile error. creepkit's styles therefore use
// only the std::string overloads (error->all(FLERR, std::string(...)), utils::logmesg(lmp, std::string)).
//
// Open MPI's C++ bindings are kept out with OMPI_SKIP_MPICXX (the build defines it; they are deprecated and
// LAMMPS does not use them).
#include <fmt/format.h>

namespace creepkit::lammps::detail {
template <typename...>
inline constexpr bool kNeverInstantiated = false;
}  // namespace creepkit::lammps::detail

namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S&, const Args&... args) {
  static_assert(creepkit::lammps::detail::kNeverInstantiated<S, Args...>,
                "the fmt-variadic LAMMPS calls do not link against Debian's liblammps (fmt 7 inside); "
                "use the std::string overloads");
  return fmt::make_format_args(args...);
}
}  // namespace fmt

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "utils.h"
