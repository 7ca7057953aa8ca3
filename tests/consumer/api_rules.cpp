// SPDX-License-Identifier: Apache-2.0
// The flight rules of the public API, checked at compile time against the installed
// headers: no exceptions across it (noexcept), no hidden ownership (the value types
// are trivially destructible, so they hold no heap memory), work storage the caller's.
#include <boundloc/box.hpp>
#include <boundloc/codec/nlink.hpp>
#include <boundloc/estimate.hpp>
#include <boundloc/interval.hpp>
#include <boundloc/problem.hpp>
#include <boundloc/result.hpp>
#include <boundloc/solver.hpp>
#include <boundloc/tracker.hpp>
#include <boundloc/version.hpp>

#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>

#ifdef CONSUMER_PACKAGE_VERSION_MAJOR  // set by CMakeLists.txt from find_package's boundloc_VERSION
static_assert(BOUNDLOC_VERSION_MAJOR == CONSUMER_PACKAGE_VERSION_MAJOR &&
                  BOUNDLOC_VERSION_MINOR == CONSUMER_PACKAGE_VERSION_MINOR &&
                  BOUNDLOC_VERSION_PATCH == CONSUMER_PACKAGE_VERSION_PATCH,
              "boundloc/version.hpp differs from the CMake package version");
#endif

namespace {

using namespace boundloc;

template <class T>
constexpr bool kPlainValue = std::is_trivially_destructible_v<T>&& std::is_trivially_copyable_v<T>;

static_assert(kPlainValue<Interval> && kPlainValue<PoseBox> && kPlainValue<Problem> && kPlainValue<Result>,
              "epoch values must not own memory");
static_assert(kPlainValue<SolverWorkspace<2>>, "the workspace is plain caller storage");
static_assert(std::is_trivially_destructible_v<Solver> && !std::is_copy_constructible_v<Solver>,
              "the solver owns nothing and is not copied while it points at a problem");

static_assert(noexcept(std::declval<Problem&>().validate()));
static_assert(noexcept(std::declval<Problem&>().add_landmark(0, Box3{})));
static_assert(noexcept(std::declval<Problem&>().add_robot(0, PoseBox{})));
static_assert(noexcept(std::declval<Problem&>().add_inter_range(0, 1, Interval(1.0))));
static_assert(noexcept(std::declval<Solver&>().start(std::declval<Problem&>(), std::declval<WorkspaceView>(),
                                                     nullptr)));
static_assert(noexcept(std::declval<Solver&>().step(1)));
static_assert(noexcept(std::declval<Solver&>().current_enclosure(std::declval<Result&>())));
static_assert(noexcept(std::declval<Solver&>().finish(std::declval<Result&>())));
static_assert(noexcept(std::declval<Solver&>().solve(std::declval<Problem&>(), std::declval<WorkspaceView>(), nullptr,
                                                     std::declval<Result&>())));
static_assert(noexcept(to_string(SolveStatus::Complete)) && noexcept(to_string(ProblemError::Ok)));
static_assert(std::is_trivially_destructible_v<Tracker> && !std::is_copy_constructible_v<Tracker>,
              "the tracker is fixed storage and is not copied while it points at its epoch");
static_assert(kPlainValue<MotionBounds> && kPlainValue<Track>);
static_assert(noexcept(std::declval<Tracker&>().solve(std::uint64_t{0}, std::declval<Problem&>(),
                                                      std::span<const MotionBounds>{}, std::declval<WorkspaceView>(),
                                                      nullptr, std::declval<Result&>())));
static_assert(noexcept(std::declval<Tracker&>().start(std::uint64_t{0}, std::declval<Problem&>(),
                                                      std::span<const MotionBounds>{}, std::declval<WorkspaceView>(),
                                                      nullptr)));
static_assert(noexcept(std::declval<Tracker&>().step(1)) && noexcept(std::declval<Tracker&>().reset()));
static_assert(noexcept(std::declval<Tracker&>().finish(std::declval<Result&>())));
static_assert(noexcept(std::declval<Interval>() * std::declval<Interval>()));
static_assert(noexcept(sin(std::declval<Interval>())) && noexcept(sqrt(std::declval<Interval>())));
static_assert(std::is_nothrow_default_constructible_v<codec::NlinkDecoder>);
static_assert(noexcept(std::declval<codec::NlinkDecoder&>().feed(std::span<const std::uint8_t>{}, std::uint64_t{0},
                                                                 std::declval<hal::SampleSink&>())));

}  // namespace
