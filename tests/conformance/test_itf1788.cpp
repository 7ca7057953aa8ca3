// SPDX-License-Identifier: Apache-2.0
// IEEE 1788 conformance (ITF1788 vectors in ../shared/data/itf1788): for every
// bare-interval case of an operation the kernel has, the kernel's result must
// contain the expected (tightest) result. Prints per operation how many cases
// are exactly tight and a histogram of how many ulps the others are wider.
// No MPFR needed: runs on the host and on AArch64 under qemu.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>

#include "conformance/itl.hpp"

namespace {

using boundloc::Interval;
using boundloc::kInf;
using boundloc::itl::Case;
using boundloc::itl::Value;

std::int64_t ordinal(double x) {
  const auto b = std::bit_cast<std::int64_t>(x);
  return b < 0 ? -(b & 0x7fff'ffff'ffff'ffffLL) : b;
}

/// Kernel results for a case (1 or 2 intervals); false when the op is not ours.
using Eval = std::function<bool(const std::vector<Value>&, std::vector<Interval>&)>;

Interval I(const std::vector<Value>& a, std::size_t i) { return a.at(i).x; }
int N(const std::vector<Value>& a, std::size_t i) { return static_cast<int>(a.at(i).number); }

std::map<std::string, Eval> ops() {
  using V = const std::vector<Value>&;
  using R = std::vector<Interval>&;
  std::map<std::string, Eval> m;
  auto un = [&m](const char* n, Interval (*f)(const Interval&)) {
    m[n] = [f](V a, R r) {
      r = {f(I(a, 0))};
      return true;
    };
  };
  auto bin = [&m](const char* n, Interval (*f)(const Interval&, const Interval&)) {
    m[n] = [f](V a, R r) {
      r = {f(I(a, 0), I(a, 1))};
      return true;
    };
  };
  bin("add", [](const Interval& a, const Interval& b) { return a + b; });
  bin("sub", [](const Interval& a, const Interval& b) { return a - b; });
  bin("mul", [](const Interval& a, const Interval& b) { return a * b; });
  bin("div", [](const Interval& a, const Interval& b) { return a / b; });
  bin("min", [](const Interval& a, const Interval& b) { return min(a, b); });
  bin("max", [](const Interval& a, const Interval& b) { return max(a, b); });
  bin("atan2", [](const Interval& y, const Interval& x) { return atan2(y, x); });
  un("neg", [](const Interval& a) { return -a; });
  un("pos", [](const Interval& a) { return a; });
  un("recip", [](const Interval& a) { return recip(a); });
  un("sqr", [](const Interval& a) { return sqr(a); });
  un("sqrt", [](const Interval& a) { return sqrt(a); });
  un("abs", [](const Interval& a) { return abs(a); });
  un("exp", [](const Interval& a) { return exp(a); });
  un("log", [](const Interval& a) { return log(a); });
  un("sin", [](const Interval& a) { return sin(a); });
  un("cos", [](const Interval& a) { return cos(a); });
  un("tan", [](const Interval& a) { return tan(a); });
  un("asin", [](const Interval& a) { return asin(a); });
  un("acos", [](const Interval& a) { return acos(a); });
  un("atan", [](const Interval& a) { return atan(a); });
  m["pown"] = [](V a, R r) {
    r = {pow(I(a, 0), N(a, 1))};
    return true;
  };
  // Reverse operations: xRev(c) is xRevBin(c, entire).
  using Bw = bool (*)(const Interval&, Interval&);
  auto rev = [&m](const char* n, Bw f) {
    m[n] = [f](V a, R r) {
      Interval x = Interval::entire();
      (void)f(I(a, 0), x);
      r = {x};
      return true;
    };
    m[std::string(n) + "Bin"] = [f](V a, R r) {
      Interval x = I(a, 1);
      (void)f(I(a, 0), x);
      r = {x};
      return true;
    };
  };
  rev("sqrRev", [](const Interval& c, Interval& x) { return bwd_sqr(c, x); });
  rev("absRev", [](const Interval& c, Interval& x) { return bwd_abs(c, x); });
  rev("sinRev", [](const Interval& c, Interval& x) { return bwd_sin(c, x); });
  rev("cosRev", [](const Interval& c, Interval& x) { return bwd_cos(c, x); });
  rev("tanRev", [](const Interval& c, Interval& x) { return bwd_tan(c, x); });
  m["pownRev"] = [](V a, R r) {
    Interval x = Interval::entire();
    (void)bwd_pow(I(a, 0), x, N(a, 1));
    r = {x};
    return true;
  };
  m["pownRevBin"] = [](V a, R r) {
    Interval x = I(a, 1);
    (void)bwd_pow(I(a, 0), x, N(a, 2));
    r = {x};
    return true;
  };
  m["mulRev"] = [](V a, R r) {
    r = {mul_rev(I(a, 0), I(a, 1), Interval::entire())};
    return true;
  };
  m["mulRevTen"] = [](V a, R r) {
    r = {mul_rev(I(a, 0), I(a, 1), I(a, 2))};
    return true;
  };
  m["mulRevToPair"] = [](V a, R r) {
    Interval r1, r2;
    mul_rev_to_pair(I(a, 0), I(a, 1), r1, r2);
    r = {r1, r2};
    return true;
  };
  // div_to_pair(c, b) is mulRevToPair(b, c) except when 0 ∈ b and 0 ∈ c (where
  // mulRevToPair is entire, the quotient set is {c / b : b != 0} only): checked on
  // the other cases.
  m["mulRevToPair/div_to_pair"] = [](V a, R r) {
    if (I(a, 0).contains(0.0) && I(a, 1).contains(0.0)) return false;
    Interval r1, r2;
    div_to_pair(I(a, 1), I(a, 0), r1, r2);
    r = {r1, r2};
    return true;
  };
  return m;
}

/// Histogram of bound excess, in ulps, over all bounds that are not tight.
struct Hist {
  long cases = 0, tight_cases = 0, fails = 0;
  std::map<std::string, long> bins;
  void bound(double k, double e, int dir) {
    if (k == e || (std::isinf(e) && k == e)) return;
    if (std::isinf(k)) {
      ++bins["unbounded"];
      return;
    }
    const __int128 d =
        dir < 0 ? static_cast<__int128>(ordinal(e)) - ordinal(k) : static_cast<__int128>(ordinal(k)) - ordinal(e);
    const char* b = d <= 1 ? "1" : d <= 2 ? "2" : d <= 4 ? "3-4" : d <= 8 ? "5-8" : d <= 16 ? "9-16" : ">16";
    ++bins[b];
  }
  std::string str() const {
    std::string s;
    for (const char* k : {"1", "2", "3-4", "5-8", "9-16", ">16", "unbounded", "nonempty-for-empty"}) {
      const auto it = bins.find(k);
      if (it != bins.end()) s += std::string(" ") + k + ":" + std::to_string(it->second);
    }
    return s;
  }
};

/// True when the union of the kernel pieces covers e.
bool covers(const std::vector<Interval>& k, const Interval& e) {
  if (e.is_empty()) return true;
  for (const Interval& p : k)
    if (e.is_subset(p)) return true;
  if (k.size() == 2 && !k[0].is_empty() && !k[1].is_empty()) {
    const Interval& a = k[0].lb() <= k[1].lb() ? k[0] : k[1];
    const Interval& b = k[0].lb() <= k[1].lb() ? k[1] : k[0];
    if (a.ub() >= b.lb()) return e.is_subset(hull(a, b));
  }
  return false;
}

TEST(Itf1788, KernelContainsEveryExpectedResult) {
  const std::string dir = std::string(BOUNDLOC_SHARED_DIR) + "/data/itf1788/";
  const auto table = ops();
  std::map<std::string, Hist> per_op;
  Hist total;
  long skipped_other_op = 0, files = 0, decorated = 0;
  std::map<std::string, long> other_ops;
  std::map<std::string, std::map<std::string, long>> skipped;  // reason -> op -> cases of a kernel operation
  for (const char* f : {"libieeep1788_elem.itl", "libieeep1788_rev.itl", "libieeep1788_mul_rev.itl", "atan2.itl"}) {
    const std::string text = boundloc::itl::read_file(dir + f);
    ASSERT_FALSE(text.empty()) << "cannot read " << dir + f;
    ++files;
    std::vector<std::string> errors;
    const std::vector<Case> cases = boundloc::itl::parse(text, errors);
    EXPECT_TRUE(errors.empty()) << f << ": " << (errors.empty() ? "" : errors.front());
    EXPECT_GT(cases.size(), 10u) << f;
    for (const Case& c : cases) {
      const auto it = table.find(c.op);
      if (it == table.end()) {
        ++skipped_other_op;
        ++other_ops[c.op];
        continue;
      }
      if (c.skip) {
        ++skipped[c.skip_reason][c.op];
        // A NaI has no bare interval; anything else of a kernel operation must be checked.
        EXPECT_EQ(c.skip_reason, "nai") << f << ":" << c.line << " skipped (" << c.skip_reason << "): " << c.text;
        continue;
      }
      decorated += c.decorated ? 1 : 0;
      if (c.op == "mulRevToPair") {  // the same vectors also for div_to_pair
        std::vector<Interval> k2;
        if (table.at("mulRevToPair/div_to_pair")(c.args, k2)) {
          Hist& h2 = per_op["div_to_pair"];
          ++h2.cases;
          bool ok2 = true;
          for (const Value& e : c.results) ok2 = ok2 && covers(k2, e.x);
          if (!ok2) {
            ++h2.fails;
            ++total.fails;
            ADD_FAILURE() << f << ":" << c.line << " div_to_pair misses expected: " << c.text;
          } else if ((k2[0] == c.results[0].x && k2[1] == c.results[1].x) ||
                     (k2[0] == c.results[1].x && k2[1] == c.results[0].x)) {
            ++h2.tight_cases;
          }
        }
      }
      std::vector<Interval> k;
      bool bad_args = false;
      for (const Value& v : c.args)
        bad_args |= v.kind == Value::Kind::Number && c.op != "pown" && c.op.find("pownRev") != 0;
      ASSERT_FALSE(bad_args) << c.text;
      it->second(c.args, k);
      Hist& h = per_op[c.op];
      ++h.cases;
      ++total.cases;
      ASSERT_EQ(k.size(), c.results.size()) << f << ":" << c.line << " " << c.text;
      bool ok = true, tight = true;
      if (k.size() == 1) {
        ok = c.results[0].x.is_subset(k[0]);
        tight = k[0] == c.results[0].x;
      } else {
        for (const Value& e : c.results) ok = ok && covers(k, e.x);
        // Tight when the pieces equal the expected ones (in either order).
        tight =
            (k[0] == c.results[0].x && k[1] == c.results[1].x) || (k[0] == c.results[1].x && k[1] == c.results[0].x);
      }
      if (!ok) {
        ++h.fails;
        ++total.fails;
        std::string got;
        for (const Interval& p : k) got += "[" + std::to_string(p.lb()) + ", " + std::to_string(p.ub()) + "] ";
        ADD_FAILURE() << f << ":" << c.line << " kernel misses expected: " << c.text << "   kernel: " << got;
        continue;
      }
      if (tight) {
        ++h.tight_cases;
        ++total.tight_cases;
        continue;
      }
      if (std::getenv("BOUNDLOC_ITF_VERBOSE")) {
        std::string got;
        char b[96];
        for (const Interval& p : k) {
          std::snprintf(b, sizeof b, "[%a, %a] ", p.lb(), p.ub());
          got += b;
        }
        std::printf("[itf1788] not tight %s:%d %s   kernel: %s\n", f, c.line, c.text.c_str(), got.c_str());
      }
      for (std::size_t i = 0; i < k.size(); ++i) {
        const Interval& e = k.size() == 1 ? c.results[0].x : c.results[std::min(i, c.results.size() - 1)].x;
        if (e.is_empty()) {
          if (!k[i].is_empty()) {
            ++h.bins["nonempty-for-empty"];
            ++total.bins["nonempty-for-empty"];
          }
          continue;
        }
        if (k[i].is_empty()) continue;
        h.bound(k[i].lb(), e.lb(), -1);
        h.bound(k[i].ub(), e.ub(), +1);
        total.bound(k[i].lb(), e.lb(), -1);
        total.bound(k[i].ub(), e.ub(), +1);
      }
    }
  }
  std::printf("[itf1788] %-13s %6s %6s %5s  wider bounds by ulps\n", "op", "cases", "tight", "fail");
  for (const auto& [op, h] : per_op)
    std::printf("[itf1788] %-13s %6ld %6ld %5ld %s\n", op.c_str(), h.cases, h.tight_cases, h.fails, h.str().c_str());
  std::printf("[itf1788] %-13s %6ld %6ld %5ld %s\n", "TOTAL", total.cases, total.tight_cases, total.fails,
              total.str().c_str());
  std::printf("[itf1788] checked %ld cases, %ld of them decorated (their bare intervals)\n", total.cases, decorated);
  for (const auto& [reason, by_op] : skipped) {
    long n = 0;
    std::string list;
    for (const auto& [op, k] : by_op) n += k, list += " " + op + ":" + std::to_string(k);
    std::printf("[itf1788] skipped, %s: %ld cases of kernel operations (%s )\n", reason.c_str(), n, list.c_str());
  }
  {
    std::string list;
    for (const auto& [op, k] : other_ops) list += " " + op + ":" + std::to_string(k);
    std::printf("[itf1788] skipped, operation not in the kernel: %ld cases of %zu operations (%s )\n", skipped_other_op,
                other_ops.size(), list.c_str());
  }
  EXPECT_EQ(files, 4);
  EXPECT_GE(total.cases, 2617);  // decorated cases included (their bare intervals)
  EXPECT_EQ(total.fails, 0);
  // Every operation the kernel claims must have been exercised.
  for (const char* op :
       {"add",    "sub",       "mul",     "div",        "sqr",        "sqrt",      "pown",      "exp",
        "log",    "sin",       "cos",     "tan",        "asin",       "acos",      "atan",      "atan2",
        "abs",    "min",       "max",     "neg",        "recip",      "mulRev",    "mulRevTen", "mulRevToPair",
        "sqrRev", "sqrRevBin", "pownRev", "pownRevBin", "sinRev",     "sinRevBin", "cosRev",    "cosRevBin",
        "tanRev", "tanRevBin", "absRev",  "absRevBin",  "div_to_pair"})
    EXPECT_GT(per_op[op].cases, 0) << op;
}

TEST(Itf1788, ParserReadsLiteralsOutward) {
  double lo = 0.0, hi = 0.0;
  ASSERT_TRUE(boundloc::itl::parse_bound("0.1", -1, lo));
  ASSERT_TRUE(boundloc::itl::parse_bound("0.1", +1, hi));
  EXPECT_LT(lo, hi);
  EXPECT_EQ(std::nextafter(lo, 1.0), hi);
  ASSERT_TRUE(boundloc::itl::parse_bound("0X1.921FB54442D18P+1", -1, lo));
  EXPECT_EQ(lo, 0x1.921fb54442d18p+1);
  ASSERT_TRUE(boundloc::itl::parse_bound("-infinity", -1, lo));
  EXPECT_EQ(lo, -kInf);
  ASSERT_TRUE(boundloc::itl::parse_bound("1e400", +1, hi));
  EXPECT_EQ(hi, kInf);
  ASSERT_TRUE(boundloc::itl::parse_bound("1e400", -1, lo));
  EXPECT_EQ(lo, std::numeric_limits<double>::max());
  EXPECT_FALSE(boundloc::itl::parse_bound("1.0x", -1, lo));
  std::vector<std::string> err;
  const auto cs = boundloc::itl::parse(
      "/* c */ testcase t { add [1.0, 2.0] [empty] = [empty]; pown [0.1,0.1] 2 = [0.01, 0.01];"
      " neg [1.0,2.0]_com = [-2.0,-1.0]_com; }",
      err);
  ASSERT_TRUE(err.empty());
  ASSERT_EQ(cs.size(), 3u);
  EXPECT_EQ(cs[0].op, "add");
  EXPECT_TRUE(cs[0].args[1].x.is_empty());
  EXPECT_EQ(cs[1].args[1].kind, Value::Kind::Number);
  EXPECT_FALSE(cs[2].skip);  // decorated: checked on the bare interval
  EXPECT_TRUE(cs[2].decorated);
  EXPECT_EQ(cs[2].args[0].x, Interval(1.0, 2.0));
  const auto nai =
      boundloc::itl::parse("testcase t { add [nai] [1.0,2.0]_trv = [nai]; neg [empty]_ill = [empty]_ill; }", err);
  ASSERT_TRUE(err.empty());
  ASSERT_EQ(nai.size(), 2u);
  EXPECT_TRUE(nai[0].skip);
  EXPECT_EQ(nai[1].skip_reason, "nai");
}

}  // namespace
