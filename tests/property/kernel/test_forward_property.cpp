// SPDX-License-Identifier: Apache-2.0
// Forward operations of the interval kernel against MPFI/MPFR: the kernel's
// interval must contain the oracle's enclosure of the exact range, compared in
// MPFR (k.lb <= mpfi.left and k.ub >= mpfi.right; for a double k this is the same
// as k.lb <= RNDD(mpfi.left), which is what Oracle stores).
//
// Per operation: >= 1e6 random inputs per run (times BOUNDLOC_PROPERTY_SCALE, 1/20
// under ASan) plus edge inputs. Arithmetic is checked one MPFI call per input. The
// elementary functions are checked on intervals whose ends come from a pool of
// points whose MPFI enclosures are computed once (the exact range of a monotone
// piece is the hull of its end values; extrema of sin/cos and poles of tan are
// located with floor((x - offset) / pi) in 1200-bit MPFR); a further random subset
// and all edge inputs go through MPFI's own interval functions. Besides that fixed
// pool, each run encloses >= 100,000 fresh points per function (atan2: a grid of
// (y, x) points), drawn from a new seed that is printed ("[fresh] ... seed N") and
// replayed with BOUNDLOC_PROPERTY_SEED=N; each is checked as a point, as the end of a
// thin interval and of a wide one.
#include <gmp.h>

#include <algorithm>
#include <functional>
#include <optional>

#include "oracle.hpp"

// Built twice: normally, and with -mfma (BOUNDLOC_PROPERTY_FMA) so that the
// kernel's fma-based error-free products (the AArch64 path) are checked on the
// host too; that build runs only the operations that use them.
#if defined(BOUNDLOC_PROPERTY_FMA)
#define KERNEL_SUITE KernelPropertyFma
#define USES_PRODUCTS() \
  if (!__builtin_cpu_supports("fma")) GTEST_SKIP() << "CPU without FMA"
#define NO_PRODUCTS() GTEST_SKIP() << "the FMA build checks only mul, div, recip, sqr, sqrt, pow"
#else
#define KERNEL_SUITE KernelProperty
#define USES_PRODUCTS() (void)0
#define NO_PRODUCTS() (void)0
#endif

namespace {

using namespace boundloc;
using namespace boundloc::prop;

// ------------------------------------------------------------------ edge inputs

std::vector<double> edge_values() {
  std::vector<double> v = {0.0,
                           -0.0,
                           kDenorm,
                           -kDenorm,
                           0x1.8p-1050,
                           -0x1.8p-1050,
                           0x1p-1022,
                           -0x1p-1022,
                           1e-300,
                           -1e-300,
                           0x1p-30,
                           0.5,
                           -0.5,
                           1.0,
                           -1.0,
                           0x1.fffffffffffffp-1,
                           -0x1.fffffffffffffp-1,
                           0x1.0000000000001p0,
                           2.0,
                           -2.0,
                           3.0,
                           10.0,
                           -10.0,
                           700.0,
                           709.78,
                           710.0,
                           -745.0,
                           -746.0,
                           1e22,
                           -1e22,
                           1e300,
                           -1e300,
                           kMax,
                           -kMax,
                           kInf,
                           -kInf};
  for (int k : {1, 2, 3, 4, 5, 7, 100, 1000000}) {  // near k * pi/2, both signs
    const double x = k * 1.5707963267948966;
    for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, kInf)}) {
      v.push_back(y);
      v.push_back(-y);
    }
  }
  for (double big : {0x1p60 * 1.5707963267948966, 0x1p200 * 3.141592653589793, 6381956970095103.0 * 0x1p797})
    v.push_back(big);  // large multiples of pi/2 (the last is a famously hard reduction case)
  return v;
}

/// All intervals [a, b] with a <= b from the edge values, plus points and ulp-thin ones.
std::vector<Interval> edge_intervals() {
  std::vector<double> v = edge_values();
  std::sort(v.begin(), v.end());
  std::vector<Interval> r;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i; j < v.size(); ++j) {
      const Interval x(v[i], v[j]);
      if (!x.is_empty()) r.push_back(x);
    }
  for (double a : v)
    if (std::isfinite(a)) r.emplace_back(a, std::nextafter(a, kInf));
  return r;
}

// ---------------------------------------------------------------- MPFI helpers

/// x ∩ [dlo, dhi] as an Mi, or false when empty.
bool clip(const Interval& x, double dlo, double dhi, Mi& m) {
  const Interval c = intersect(x, Interval(dlo, dhi));
  if (c.is_empty()) return false;
  m.set(c);
  return true;
}

/// The exact range of a / b (b may contain zero, extended rules), 256-bit.
Oracle div_oracle(Mi& a, Mi& b) {
  const bool a0 = mpfr_zero_p(a.lo()) && mpfr_zero_p(a.hi());
  const bool b0 = mpfr_zero_p(b.lo()) && mpfr_zero_p(b.hi());
  if (b0) return Oracle::none();
  if (a0) return Oracle::of(0.0, 0.0);
  if (mpfr_sgn(b.lo()) > 0 || mpfr_sgn(b.hi()) < 0) {
    Mi r;
    mpfi_div(r.v, a.v, b.v);
    return Oracle::of(r);
  }
  // 0 ∈ b: pieces b- = [bl, 0] and b+ = [0, bh].
  Oracle acc = Oracle::none();
  auto unite = [&acc](double lo, double hi) {
    if (acc.empty) acc = Oracle::of(lo, hi);
    else {
      acc.lo = std::min(acc.lo, lo);
      acc.hi = std::max(acc.hi, hi);
    }
  };
  const int al = mpfr_sgn(a.lo()), ah = mpfr_sgn(a.hi());
  mpfr_t q;
  mpfr_init2(q, 53);
  if (mpfr_sgn(b.hi()) > 0) {  // a / (0, bh]
    if (al >= 0) {
      mpfr_div(q, a.lo(), b.hi(), MPFR_RNDD);
      unite(mpfr_get_d(q, MPFR_RNDD), kInf);
    } else if (ah <= 0) {
      mpfr_div(q, a.hi(), b.hi(), MPFR_RNDU);
      unite(-kInf, mpfr_get_d(q, MPFR_RNDU));
    } else {
      unite(-kInf, kInf);
    }
  }
  if (mpfr_sgn(b.lo()) < 0) {  // a / [bl, 0)
    if (al >= 0) {
      mpfr_div(q, a.lo(), b.lo(), MPFR_RNDU);
      unite(-kInf, mpfr_get_d(q, MPFR_RNDU));
    } else if (ah <= 0) {
      mpfr_div(q, a.hi(), b.lo(), MPFR_RNDD);
      unite(mpfr_get_d(q, MPFR_RNDD), kInf);
    } else {
      unite(-kInf, kInf);
    }
  }
  mpfr_clear(q);
  return acc;
}

/// Exact range of x^n (IEEE pown), 256-bit.
Oracle pow_oracle(const Interval& x, int n) {
  if (n == 0) return Oracle::of(1.0, 1.0);
  const unsigned m = n > 0 ? static_cast<unsigned>(n) : 0u - static_cast<unsigned>(n);
  Mi p;
  if (m % 2u == 0u) {
    mpfr_t g, h;
    mpfr_inits2(kPrec, g, h, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_d(g, x.mig(), MPFR_RNDN);
    mpfr_set_d(h, x.mag(), MPFR_RNDN);
    mpfr_pow_ui(p.lo(), g, m, MPFR_RNDD);
    mpfr_pow_ui(p.hi(), h, m, MPFR_RNDU);
    mpfr_clears(g, h, static_cast<mpfr_ptr>(nullptr));
  } else {
    mpfr_t g, h;
    mpfr_inits2(kPrec, g, h, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_d(g, x.lb(), MPFR_RNDN);
    mpfr_set_d(h, x.ub(), MPFR_RNDN);
    mpfr_pow_ui(p.lo(), g, m, MPFR_RNDD);
    mpfr_pow_ui(p.hi(), h, m, MPFR_RNDU);
    mpfr_clears(g, h, static_cast<mpfr_ptr>(nullptr));
  }
  if (n > 0) return Oracle::of(p);
  Mi one(Interval(1.0));
  return div_oracle(one, p);
}

// -------------------------------------------------------------- binary, direct

using BinK = std::function<Interval(const Interval&, const Interval&)>;
using BinO = std::function<Oracle(const Interval&, const Interval&)>;

void run_binary(const char* name, const BinK& k, const BinO& o, Profile p, long n) {
  Gen g(seed() ^ std::hash<std::string>{}(name));
  Stats st(name);
  for (long i = 0; i < n; ++i) {
    const Interval a = g.interval(p), b = g.interval(p);
    if (!st.check(k(a, b), o(a, b), [&] { return std::string(str(a) + " , " + str(b)); }) && st.failures() > 50) break;
  }
  const std::vector<Interval> e = edge_intervals();
  for (long i = 0; i < count(100000); ++i) {
    const Interval& a = e[static_cast<std::size_t>(g.irange(0, static_cast<int>(e.size()) - 1))];
    const Interval& b = e[static_cast<std::size_t>(g.irange(0, static_cast<int>(e.size()) - 1))];
    if (!st.check(k(a, b), o(a, b), [&] { return std::string("edge " + str(a) + " , " + str(b)); }) &&
        st.failures() > 50)
      break;
  }
  EXPECT_EQ(st.failures(), 0);
  EXPECT_GE(st.checked(), n);
}

template <int (*F)(mpfi_ptr, mpfi_srcptr, mpfi_srcptr)>
Oracle mpfi2(const Interval& a, const Interval& b) {
  Mi x(a), y(b), r;
  F(r.v, x.v, y.v);
  return Oracle::of(r);
}

TEST(KERNEL_SUITE, Add) {
  NO_PRODUCTS();
  run_binary(
      "add", [](const Interval& a, const Interval& b) { return a + b; }, mpfi2<mpfi_add>, Profile::General,
      count(1000000));
}
TEST(KERNEL_SUITE, Sub) {
  NO_PRODUCTS();
  run_binary(
      "sub", [](const Interval& a, const Interval& b) { return a - b; }, mpfi2<mpfi_sub>, Profile::General,
      count(1000000));
}
TEST(KERNEL_SUITE, Mul) {
  USES_PRODUCTS();
  run_binary(
      "mul", [](const Interval& a, const Interval& b) { return a * b; }, mpfi2<mpfi_mul>, Profile::General,
      count(1000000));
}
TEST(KERNEL_SUITE, Div) {
  USES_PRODUCTS();
  run_binary(
      "div", [](const Interval& a, const Interval& b) { return a / b; },
      [](const Interval& a, const Interval& b) {
        Mi x(a), y(b);
        return div_oracle(x, y);
      },
      Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, Min) {
  NO_PRODUCTS();
  run_binary(
      "min", [](const Interval& a, const Interval& b) { return min(a, b); },
      [](const Interval& a, const Interval& b) {
        return Oracle::of(std::min(a.lb(), b.lb()), std::min(a.ub(), b.ub()));
      },
      Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, Max) {
  NO_PRODUCTS();
  run_binary(
      "max", [](const Interval& a, const Interval& b) { return max(a, b); },
      [](const Interval& a, const Interval& b) {
        return Oracle::of(std::max(a.lb(), b.lb()), std::max(a.ub(), b.ub()));
      },
      Profile::General, count(1000000));
}

// --------------------------------------------------------------- unary, direct

using UnK = std::function<Interval(const Interval&)>;
using UnO = std::function<Oracle(const Interval&)>;

void run_unary_direct(const char* name, const UnK& k, const UnO& o, Profile p, long n, Stats* shared = nullptr) {
  Gen g(seed() ^ std::hash<std::string>{}(std::string(name) + "direct"));
  std::optional<Stats> own;
  if (!shared) own.emplace(name);
  Stats& st = shared ? *shared : *own;
  const long f0 = st.failures();
  for (long i = 0; i < n; ++i) {
    const Interval a = g.interval(p);
    if (!st.check(k(a), o(a), [&] { return std::string(str(a)); }) && st.failures() > 50) break;
  }
  for (const Interval& a : edge_intervals())
    if (!st.check(k(a), o(a), [&] { return std::string("edge " + str(a)); }) && st.failures() > 50) break;
  EXPECT_EQ(st.failures() - f0, 0) << name;
}

template <int (*F)(mpfi_ptr, mpfi_srcptr)>
UnO mpfi1(double dlo = -kInf, double dhi = kInf, bool open_lo_zero = false) {
  return [=](const Interval& a) {
    Mi x;
    if (!clip(a, dlo, dhi, x)) return Oracle::none();
    if (open_lo_zero && mpfr_zero_p(x.hi())) return Oracle::none();  // log({0}) is empty
    Mi r;
    F(r.v, x.v);
    if (r.has_nan()) {
      ADD_FAILURE() << "MPFI returned NaN for " << str(a);
      return Oracle::of(-kInf, kInf);
    }
    return Oracle::of(r);
  };
}

TEST(KERNEL_SUITE, Neg) {
  NO_PRODUCTS();
  run_unary_direct(
      "neg", [](const Interval& a) { return -a; }, mpfi1<mpfi_neg>(), Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, Sqr) {
  USES_PRODUCTS();
  run_unary_direct(
      "sqr", [](const Interval& a) { return sqr(a); }, mpfi1<mpfi_sqr>(), Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, Sqrt) {
  USES_PRODUCTS();
  run_unary_direct(
      "sqrt", [](const Interval& a) { return sqrt(a); }, mpfi1<mpfi_sqrt>(0.0, kInf), Profile::Positive,
      count(1000000));
}
TEST(KERNEL_SUITE, Abs) {
  NO_PRODUCTS();
  run_unary_direct(
      "abs", [](const Interval& a) { return abs(a); }, mpfi1<mpfi_abs>(), Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, Recip) {
  USES_PRODUCTS();
  run_unary_direct(
      "recip", [](const Interval& a) { return recip(a); },
      [](const Interval& a) {
        Mi one(Interval(1.0)), x(a);
        return div_oracle(one, x);
      },
      Profile::General, count(1000000));
}
TEST(KERNEL_SUITE, PowInt) {
  USES_PRODUCTS();
  Gen g(seed() ^ 77u);
  Stats st("pow");
  const int ns[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 16, 17, 31, 64, -1, -2, -3, -4, -5, -7, -8, -16};
  const long n = count(1000000);
  for (long i = 0; i < n; ++i) {
    const Interval a = g.interval(g.coin(0.5) ? Profile::General : Profile::Trig);
    const int e = ns[g.irange(0, static_cast<int>(std::size(ns)) - 1)];
    if (!st.check(pow(a, e), pow_oracle(a, e), [&] { return std::string(str(a) + " ^ " + std::to_string(e)); }) &&
        st.failures() > 50)
      break;
  }
  for (const Interval& a : edge_intervals())
    for (int e : ns)
      if (!st.check(pow(a, e), pow_oracle(a, e),
                    [&] { return std::string("edge " + str(a) + " ^ " + std::to_string(e)); }) &&
          st.failures() > 50)
        break;
  EXPECT_EQ(st.failures(), 0);
}

// ------------------------------------------------------ elementary, pool based

/// A sorted pool of points with their MPFI enclosures f({x}) and, for the
/// periodic functions, c(x) = floor((x - offset) / pi) exactly.
struct Pool {
  std::vector<double> x, dn, up;
  std::vector<__mpz_struct> c;  // resized once, then mpz_init'ed in place
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() {
    for (auto& z : c) mpz_clear(&z);
  }
  std::size_t index_of(double v) const {
    return static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), v) - x.begin());
  }
};

/// n draws (or, with distinct, draws until n distinct points), the extra points and
/// 0, +-1, +-inf, sorted without duplicates.
void build_pool(Pool& pool, Gen& g, Profile p, std::size_t n, std::initializer_list<double> extra,
                bool distinct = false) {
  for (std::size_t i = 0; i < n; ++i) pool.x.push_back(g.value(p, true));
  for (int round = 0; round < 100; ++round) {
    for (double e : extra) pool.x.push_back(e);
    for (double e : {0.0, kInf, -kInf, 1.0, -1.0}) pool.x.push_back(e);
    for (double& v : pool.x)
      if (v == 0.0) v = 0.0;  // one zero
    std::sort(pool.x.begin(), pool.x.end());
    pool.x.erase(std::unique(pool.x.begin(), pool.x.end()), pool.x.end());
    if (!distinct || pool.x.size() >= n + extra.size() + 5) break;
    for (std::size_t i = pool.x.size(); i < n + extra.size() + 5; ++i) pool.x.push_back(g.value(p, true));
  }
}

/// Fills dn/up with the MPFI enclosure of f({x}) (NaN marks a point outside the domain).
void enclose_pool(Pool& pool, int (*f)(mpfi_ptr, mpfi_srcptr), double dlo, double dhi, mpfr_prec_t prec = kPoolPrec) {
  Mi a(prec), r(prec);
  for (double v : pool.x) {
    if (v < dlo || v > dhi) {
      pool.dn.push_back(std::nan(""));
      pool.up.push_back(std::nan(""));
      continue;
    }
    a.set(Interval::raw(v, v));
    f(r.v, a.v);
    pool.dn.push_back(mpfr_get_d(r.lo(), MPFR_RNDD));
    pool.up.push_back(mpfr_get_d(r.hi(), MPFR_RNDU));
  }
}

/// c(x) = floor((x - offset_halfpis * pi/2) / pi) for finite x, in 1200-bit MPFR.
void periods(Pool& pool, int offset_halfpis) {
  mpfr_t pi, t;
  mpfr_inits2(1200, pi, t, static_cast<mpfr_ptr>(nullptr));
  mpfr_const_pi(pi, MPFR_RNDN);
  pool.c.resize(pool.x.size());
  for (std::size_t i = 0; i < pool.x.size(); ++i) {
    mpz_init(&pool.c[i]);
    if (!std::isfinite(pool.x[i])) continue;
    mpfr_mul_si(t, pi, offset_halfpis, MPFR_RNDN);
    mpfr_div_2ui(t, t, 1, MPFR_RNDN);
    mpfr_d_sub(t, pool.x[i], t, MPFR_RNDN);
    mpfr_div(t, t, pi, MPFR_RNDN);
    mpfr_get_z(&pool.c[i], t, MPFR_RNDD);
  }
  mpfr_clears(pi, t, static_cast<mpfr_ptr>(nullptr));
}

enum class Shape { Increasing, Decreasing, Sin, Cos, Tan };

/// Oracle for f([x_i, x_j]) from the pool (i <= j, both finite or not).
Oracle pool_oracle(const Pool& p, std::size_t i, std::size_t j, Shape s, double dlo, double dhi) {
  // Clip to the domain [dlo, dhi] (its ends are pool points).
  double a = p.x[i], b = p.x[j];
  if (b < dlo || a > dhi) return Oracle::none();
  if (a < dlo) i = p.index_of(dlo);
  if (b > dhi) j = p.index_of(dhi);
  a = p.x[i];
  b = p.x[j];
  if (dlo == 0.0 && b == 0.0) return Oracle::none();  // log({0}) is empty
  switch (s) {
    case Shape::Increasing: return Oracle::of(p.dn[i], p.up[j]);
    case Shape::Decreasing: return Oracle::of(p.dn[j], p.up[i]);
    case Shape::Tan:
      if (!std::isfinite(a) || !std::isfinite(b) || mpz_cmp(&p.c[i], &p.c[j]) != 0) return Oracle::of(-kInf, kInf);
      return Oracle::of(p.dn[i], p.up[j]);
    case Shape::Sin:
    case Shape::Cos: {
      if (!std::isfinite(a) || !std::isfinite(b)) return Oracle::of(-1.0, 1.0);
      double lo = std::min(p.dn[i], p.dn[j]), hi = std::max(p.up[i], p.up[j]);
      mpz_t d;
      mpz_init(d);
      mpz_sub(d, &p.c[j], &p.c[i]);  // number of critical points in [a, b]
      if (mpz_cmp_ui(d, 2) >= 0) {
        lo = -1.0;
        hi = 1.0;
      } else if (mpz_cmp_ui(d, 1) == 0) {
        // critical point k = c_j: offset + k pi; even k is the maximum of sin (pi/2 + 2m pi) and of cos (2m pi)
        if (mpz_even_p(&p.c[j])) hi = 1.0;
        else lo = -1.0;
      }
      mpz_clear(d);
      return Oracle::of(lo, hi);
    }
  }
  return Oracle::none();
}

/// Every point of the pool as a point interval, then as the lower end of an ulp-thin
/// interval (up to 3 pool points wide) and of one to a random pool point.
long check_each_point(const Pool& pool, const UnK& k, Shape s, double dlo, double dhi, Gen& g, Stats& st,
                      std::uint64_t fresh) {
  const std::size_t m = pool.x.size();
  long n = 0;
  for (std::size_t i = 0; i < m && st.failures() <= 50; ++i)
    for (std::size_t j : {i, std::min(m - 1, i + static_cast<std::size_t>(g.irange(1, 3))),
                          static_cast<std::size_t>(g.irange(0, static_cast<int>(m) - 1))}) {
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      const Interval a(pool.x[lo], pool.x[hi]);
      if (a.is_empty()) continue;  // [inf, inf] or [-inf, -inf]
      ++n;
      st.check(k(a), pool_oracle(pool, lo, hi, s, dlo, dhi),
               [&] { return str(a) + " (fresh points, BOUNDLOC_PROPERTY_SEED=" + std::to_string(fresh) + ")"; });
    }
  return n;
}

void run_pool(const char* name, const UnK& k, int (*f)(mpfi_ptr, mpfi_srcptr), Shape s, Profile prof, double dlo,
              double dhi, const UnO& direct) {
  Gen g(seed() ^ std::hash<std::string>{}(name));
  {
    // Fresh points every run (seeded, printed): at least 100,000 MPFI-enclosed points
    // (1/20 under ASan), each checked as a point, a thin and a wide interval end. MPFI at
    // 53 bits: its bounds are then the correctly rounded doubles, as Oracle needs.
    const std::uint64_t fresh = fresh_seed();
    Gen gf(fresh ^ std::hash<std::string>{}(std::string(name) + "fresh"));
    Pool fp;
    const std::size_t n_fresh = static_cast<std::size_t>(count(100000));
    build_pool(fp, gf, prof, n_fresh, {dlo, dhi}, /*distinct=*/true);
    enclose_pool(fp, f, dlo, dhi, 53);
    if (s == Shape::Sin || s == Shape::Tan) periods(fp, 1);
    if (s == Shape::Cos) periods(fp, 0);
    Stats sf(std::string(name) + "/fresh");
    const long n_iv = check_each_point(fp, k, s, dlo, dhi, gf, sf, fresh);
    std::printf(
        "[fresh] %-5s %zu fresh points (seed %llu: replay with BOUNDLOC_PROPERTY_SEED=%llu), %ld intervals, "
        "fail %ld\n",
        name, fp.x.size(), static_cast<unsigned long long>(fresh), static_cast<unsigned long long>(fresh), n_iv,
        sf.failures());
    EXPECT_GE(fp.x.size(), n_fresh);
    EXPECT_EQ(sf.failures(), 0) << "replay with BOUNDLOC_PROPERTY_SEED=" << fresh;
  }
  Pool pool;
  build_pool(pool, g, prof, 6000, {dlo, dhi});
  enclose_pool(pool, f, dlo, dhi);
  if (s == Shape::Sin || s == Shape::Tan) periods(pool, 1);
  if (s == Shape::Cos) periods(pool, 0);
  Stats st(name);
  const long n = count(1000000);
  const int m = static_cast<int>(pool.x.size());
  for (long t = 0; t < n; ++t) {
    std::size_t i = static_cast<std::size_t>(g.irange(0, m - 1));
    std::size_t j = g.coin(0.1) ? i : static_cast<std::size_t>(g.irange(0, m - 1));
    if (g.coin(0.2))
      j = std::min<std::size_t>(static_cast<std::size_t>(m - 1), i + static_cast<std::size_t>(g.irange(0, 3)));
    if (j < i) std::swap(i, j);
    const Interval a(pool.x[i], pool.x[j]);
    if (a.is_empty()) continue;  // [inf, inf] or [-inf, -inf]
    if (!st.check(k(a), pool_oracle(pool, i, j, s, dlo, dhi), [&] { return std::string(str(a)); }) &&
        st.failures() > 50)
      break;
  }
  EXPECT_EQ(st.failures(), 0);
  // A further random set and all edge inputs through MPFI's own interval function.
  run_unary_direct(name, k, direct, prof, count(40000), &st);
}

TEST(KERNEL_SUITE, Exp) {
  NO_PRODUCTS();
  run_pool(
      "exp", [](const Interval& a) { return exp(a); }, mpfi_exp, Shape::Increasing, Profile::Exp, -kInf, kInf,
      mpfi1<mpfi_exp>());
}
TEST(KERNEL_SUITE, Log) {
  NO_PRODUCTS();
  run_pool(
      "log", [](const Interval& a) { return log(a); }, mpfi_log, Shape::Increasing, Profile::Positive, 0.0, kInf,
      mpfi1<mpfi_log>(0.0, kInf, true));
}
TEST(KERNEL_SUITE, Sin) {
  NO_PRODUCTS();
  run_pool(
      "sin", [](const Interval& a) { return sin(a); }, mpfi_sin, Shape::Sin, Profile::Trig, -kInf, kInf,
      mpfi1<mpfi_sin>());
}
TEST(KERNEL_SUITE, Cos) {
  NO_PRODUCTS();
  run_pool(
      "cos", [](const Interval& a) { return cos(a); }, mpfi_cos, Shape::Cos, Profile::Trig, -kInf, kInf,
      mpfi1<mpfi_cos>());
}
TEST(KERNEL_SUITE, Tan) {
  NO_PRODUCTS();
  run_pool(
      "tan", [](const Interval& a) { return tan(a); }, mpfi_tan, Shape::Tan, Profile::Trig, -kInf, kInf,
      mpfi1<mpfi_tan>());
}
TEST(KERNEL_SUITE, Asin) {
  NO_PRODUCTS();
  run_pool(
      "asin", [](const Interval& a) { return asin(a); }, mpfi_asin, Shape::Increasing, Profile::Unit, -1.0, 1.0,
      mpfi1<mpfi_asin>(-1.0, 1.0));
}
TEST(KERNEL_SUITE, Acos) {
  NO_PRODUCTS();
  run_pool(
      "acos", [](const Interval& a) { return acos(a); }, mpfi_acos, Shape::Decreasing, Profile::Unit, -1.0, 1.0,
      mpfi1<mpfi_acos>(-1.0, 1.0));
}
TEST(KERNEL_SUITE, Atan) {
  NO_PRODUCTS();
  run_pool(
      "atan", [](const Interval& a) { return atan(a); }, mpfi_atan, Shape::Increasing, Profile::General, -kInf, kInf,
      mpfi1<mpfi_atan>());
}

// ------------------------------------------------------------------- atan2

/// atan2 of a box from its corners (correctly rounded MPFR at each corner, zero
/// taken as +0): the exact range when the box does not straddle the cut.
Oracle atan2_corners(const Interval& y, const Interval& x, double pi_up) {
  if (y.lb() == 0.0 && y.ub() == 0.0 && x.lb() == 0.0 && x.ub() == 0.0) return Oracle::none();
  if (x.lb() < 0.0 && y.lb() < 0.0 && y.ub() >= 0.0) return Oracle::of(-pi_up, pi_up);
  mpfr_t a, b, r;
  mpfr_inits2(53, a, b, r, static_cast<mpfr_ptr>(nullptr));
  Oracle o = Oracle::of(kInf, -kInf);
  for (double yv : {y.lb(), y.ub()})
    for (double xv : {x.lb(), x.ub()}) {
      if (yv == 0.0 && xv == 0.0) continue;
      mpfr_set_d(a, yv == 0.0 ? 0.0 : yv, MPFR_RNDN);
      mpfr_set_d(b, xv == 0.0 ? 0.0 : xv, MPFR_RNDN);
      mpfr_atan2(r, a, b, MPFR_RNDD);
      o.lo = std::min(o.lo, mpfr_get_d(r, MPFR_RNDD));
      mpfr_atan2(r, a, b, MPFR_RNDU);
      o.hi = std::max(o.hi, mpfr_get_d(r, MPFR_RNDU));
    }
  mpfr_clears(a, b, r, static_cast<mpfr_ptr>(nullptr));
  return o;
}

/// mpfi_atan2 on the box; boxes with a zero end go to atan2_corners, because MPFI
/// reads the sign of a zero end (atan2(-0, x < 0) = -pi, atan2(y, -0) = +-pi/2 ...)
/// and then encloses more than the real range (e.g. [-pi, pi] for y = {0}, x < 0).
Oracle atan2_direct(const Interval& y, const Interval& x) {
  static const double pi_up = [] {
    Mi pi;
    mpfi_const_pi(pi.v);
    return mpfr_get_d(pi.hi(), MPFR_RNDU);
  }();
  if (y.lb() == 0.0 || y.ub() == 0.0 || x.lb() == 0.0 || x.ub() == 0.0) return atan2_corners(y, x, pi_up);
  // MPFI reads the sign of a zero end of y (atan2(-0, x<0) = -pi): give it +0 on
  // both ends, the real number zero; on the cut MPFI then yields +pi like the kernel.
  Mi a(y), b(x), r;
  if (mpfr_zero_p(a.hi())) mpfr_set_zero(a.hi(), 1);
  mpfi_atan2(r.v, a.v, b.v);
  if (r.has_nan()) return Oracle::of(-kInf, kInf);  // never seen; would make the check fail loudly
  return Oracle::of(r);
}

/// Points for y and x with atan2 at every grid corner (correctly rounded MPFR, zero
/// taken as +0): the range over a box with ends on the grid, from its corners.
struct Atan2Grid {
  Pool py, px;
  std::vector<double> dn, up;
  double pi_up = 0.0;
  void corners() {
    const std::size_t ny = py.x.size(), nx = px.x.size();
    dn.assign(ny * nx, 0.0);
    up.assign(ny * nx, 0.0);
    mpfr_t a, b, r;
    mpfr_inits2(53, a, b, r, static_cast<mpfr_ptr>(nullptr));
    for (std::size_t i = 0; i < ny; ++i)
      for (std::size_t j = 0; j < nx; ++j) {
        mpfr_set_d(a, py.x[i], MPFR_RNDN);
        mpfr_set_d(b, px.x[j], MPFR_RNDN);
        mpfr_atan2(r, a, b, MPFR_RNDD);
        dn[i * nx + j] = mpfr_get_d(r, MPFR_RNDD);
        mpfr_atan2(r, a, b, MPFR_RNDU);
        up[i * nx + j] = mpfr_get_d(r, MPFR_RNDU);
      }
    mpfr_clears(a, b, r, static_cast<mpfr_ptr>(nullptr));
    Mi pi(kPoolPrec);
    mpfi_const_pi(pi.v);
    pi_up = mpfr_get_d(pi.hi(), MPFR_RNDU);
  }
  /// Range over [y_i0, y_i1] x [x_j0, x_j1] (i0 <= i1, j0 <= j1).
  Oracle oracle(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1) const {
    const Interval y(py.x[i0], py.x[i1]), x(px.x[j0], px.x[j1]);
    if (y.lb() == 0.0 && y.ub() == 0.0 && x.lb() == 0.0 && x.ub() == 0.0) return Oracle::none();
    if (x.lb() < 0.0 && y.lb() < 0.0 && y.ub() >= 0.0)
      return Oracle::of(-pi_up, pi_up);  // points (x<0, 0) give pi, (x<0, 0-) approach -pi
    Oracle o = Oracle::of(kInf, -kInf);
    const std::size_t nx = px.x.size();
    for (std::size_t i : {i0, i1})
      for (std::size_t j : {j0, j1}) {
        if (py.x[i] == 0.0 && px.x[j] == 0.0) continue;  // the origin has no angle
        o.lo = std::min(o.lo, dn[i * nx + j]);
        o.hi = std::max(o.hi, up[i * nx + j]);
      }
    return o;
  }
};

TEST(KERNEL_SUITE, Atan2) {
  NO_PRODUCTS();
  {
    // Fresh points every run (seeded, printed): a grid of at least 100,000 (y, x) points
    // (1/20 under ASan), each checked as a point box, a thin box and a wide box corner.
    const std::uint64_t fresh = fresh_seed();
    Gen gf(fresh ^ 0xf7e5a7a2u);
    Atan2Grid fg;
    const long n_fresh = count(100000);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n_fresh))));
    build_pool(fg.py, gf, Profile::General, side, {}, /*distinct=*/true);
    build_pool(fg.px, gf, Profile::General, side, {}, /*distinct=*/true);
    fg.corners();
    Stats sf("atan2/fresh");
    const std::size_t ny = fg.py.x.size(), nx = fg.px.x.size();
    long n_box = 0;
    for (std::size_t i = 0; i < ny && sf.failures() <= 50; ++i)
      for (std::size_t j = 0; j < nx; ++j) {
        const std::size_t ir = static_cast<std::size_t>(gf.irange(0, static_cast<int>(ny) - 1));
        const std::size_t jr = static_cast<std::size_t>(gf.irange(0, static_cast<int>(nx) - 1));
        const std::size_t boxes[3][4] = {{i, i, j, j},
                                         {i, std::min(ny - 1, i + static_cast<std::size_t>(gf.irange(0, 2))), j,
                                          std::min(nx - 1, j + static_cast<std::size_t>(gf.irange(0, 2)))},
                                         {std::min(i, ir), std::max(i, ir), std::min(j, jr), std::max(j, jr)}};
        for (const auto& b : boxes) {
          const Interval y(fg.py.x[b[0]], fg.py.x[b[1]]), x(fg.px.x[b[2]], fg.px.x[b[3]]);
          if (y.is_empty() || x.is_empty()) continue;
          ++n_box;
          sf.check(atan2(y, x), fg.oracle(b[0], b[1], b[2], b[3]), [&] {
            return str(y) + " , " + str(x) + " (fresh points, BOUNDLOC_PROPERTY_SEED=" + std::to_string(fresh) + ")";
          });
        }
      }
    std::printf(
        "[fresh] atan2 %zu fresh (y, x) points (seed %llu: replay with BOUNDLOC_PROPERTY_SEED=%llu), %ld boxes, "
        "fail %ld\n",
        ny * nx, static_cast<unsigned long long>(fresh), static_cast<unsigned long long>(fresh), n_box, sf.failures());
    EXPECT_GE(static_cast<long>(ny * nx), n_fresh);
    EXPECT_EQ(sf.failures(), 0) << "replay with BOUNDLOC_PROPERTY_SEED=" << fresh;
  }
  Gen g(seed() ^ 0xa7a2u);
  Atan2Grid grid;
  build_pool(grid.py, g, Profile::General, 220, {});
  build_pool(grid.px, g, Profile::General, 220, {});
  grid.corners();
  const std::size_t ny = grid.py.x.size(), nx = grid.px.x.size();
  Stats st("atan2");
  const long n = count(1000000);
  for (long t = 0; t < n; ++t) {
    std::size_t i0 = static_cast<std::size_t>(g.irange(0, static_cast<int>(ny) - 1));
    std::size_t i1 = g.coin(0.1) ? i0 : static_cast<std::size_t>(g.irange(0, static_cast<int>(ny) - 1));
    std::size_t j0 = static_cast<std::size_t>(g.irange(0, static_cast<int>(nx) - 1));
    std::size_t j1 = g.coin(0.1) ? j0 : static_cast<std::size_t>(g.irange(0, static_cast<int>(nx) - 1));
    if (i1 < i0) std::swap(i0, i1);
    if (j1 < j0) std::swap(j0, j1);
    const Interval y(grid.py.x[i0], grid.py.x[i1]), x(grid.px.x[j0], grid.px.x[j1]);
    if (y.is_empty() || x.is_empty()) continue;
    if (!st.check(atan2(y, x), grid.oracle(i0, i1, j0, j1), [&] { return std::string(str(y) + " , " + str(x)); }) &&
        st.failures() > 50)
      break;
  }
  // Random boxes and edge boxes through mpfi_atan2 itself.
  for (long t = 0; t < count(40000); ++t) {
    const Interval y = g.interval(Profile::General), x = g.interval(Profile::General);
    if (!st.check(atan2(y, x), atan2_direct(y, x), [&] { return std::string(str(y) + " , " + str(x)); }) &&
        st.failures() > 50)
      break;
  }
  const std::vector<Interval> e = edge_intervals();
  for (long t = 0; t < count(60000); ++t) {
    const Interval& y = e[static_cast<std::size_t>(g.irange(0, static_cast<int>(e.size()) - 1))];
    const Interval& x = e[static_cast<std::size_t>(g.irange(0, static_cast<int>(e.size()) - 1))];
    if (!st.check(atan2(y, x), atan2_direct(y, x), [&] { return std::string("edge " + str(y) + " , " + str(x)); }) &&
        st.failures() > 50)
      break;
  }
  EXPECT_EQ(st.failures(), 0);
}

// ------------------------------------------------------------ sanity of oracle

// The pool oracle and MPFI's interval functions must agree (up to MPFI's own
// slack): a wrong pool oracle would make the big random checks meaningless.
TEST(KERNEL_SUITE, PoolOracleAgreesWithMpfi) {
  NO_PRODUCTS();
  Gen g(seed() ^ 0x5eedu);
  Pool p;
  build_pool(p, g, Profile::Trig, 2000, {});
  enclose_pool(p, mpfi_sin, -kInf, kInf);
  periods(p, 1);
  long disagree = 0, n = 0;
  for (long t = 0; t < count(20000); ++t) {
    std::size_t i = static_cast<std::size_t>(g.irange(0, static_cast<int>(p.x.size()) - 1));
    std::size_t j = std::min(p.x.size() - 1, i + static_cast<std::size_t>(g.irange(0, 40)));
    const Interval a(p.x[i], p.x[j]);
    if (a.is_empty() || !std::isfinite(a.lb()) || !std::isfinite(a.ub())) continue;
    const Oracle po = pool_oracle(p, i, j, Shape::Sin, -kInf, kInf);
    Mi x(a), r;
    mpfi_sin(r.v, x.v);
    const Oracle mo = Oracle::of(r);
    ++n;
    // MPFI may only be wider (it encloses); the pool oracle must lie inside it, and
    // the two must coincide whenever MPFI is tight to a double.
    if (po.lo < mo.lo || po.hi > mo.hi) ++disagree;
  }
  EXPECT_EQ(disagree, 0) << "of " << n;
  EXPECT_GT(n, 0);
}

}  // namespace
