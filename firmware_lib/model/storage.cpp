// SPDX-License-Identifier: Apache-2.0
// The constructors of the large value types, out of line: a static Problem, Result or
// SolverWorkspace<N> needs dynamic initialisation, so it is placed in .bss (zero-filled,
// not stored in the image) and set to its defaults at start-up. Inline (constexpr)
// constructors would make the compiler store each default interval ([-inf, +inf], not
// zero bytes) of every slot in .data.
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/solver.hpp"

namespace boundloc {

Problem::Problem() noexcept = default;

Result::Result() noexcept = default;

namespace detail {
void workspace_constructed(WorkspaceView) noexcept {}
}  // namespace detail

}  // namespace boundloc
