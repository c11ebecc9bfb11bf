// axes.cpp - the specs of a sweep's axes and shard: `key=start:stop:count`,
// `key=uniform(a,b)` / `key=normal(mu,sigma)` and `i/N` (studies/sweep.hpp).
#include "jibsim/studies/sweep.hpp"

#include <string>
#include <string_view>

#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::sweep {

namespace {

// splits "key=rest", both trimmed; false without '=' or with an empty key
bool split_key(const std::string& spec, std::string& key, std::string& rest) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) return false;
  key = trim(std::string_view(spec).substr(0, eq));
  rest = trim(std::string_view(spec).substr(eq + 1));
  return !key.empty();
}

}  // namespace

double GridAxis::value(long i) const {
  if (count <= 1) return start;
  if (i == count - 1) return stop;  // the end point exactly
  return start + (stop - start) * static_cast<double>(i) / static_cast<double>(count - 1);
}

GridAxis parse_grid_axis(const std::string& spec) {
  const char* shape = "expected KEY=START:STOP:COUNT, e.g. crane.m4=100:1000:10";
  GridAxis g;
  std::string rest;
  if (!split_key(spec, g.key, rest)) throw InputError("sweep", "grid", spec, shape);
  const auto c1 = rest.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : rest.find(':', c1 + 1);
  if (c2 == std::string::npos || rest.find(':', c2 + 1) != std::string::npos)
    throw InputError("sweep", "grid", spec, shape);
  if (!parse_double(rest.substr(0, c1), g.start))
    throw InputError("sweep", "grid", spec, "START is not a finite number");
  if (!parse_double(rest.substr(c1 + 1, c2 - c1 - 1), g.stop))
    throw InputError("sweep", "grid", spec, "STOP is not a finite number");
  if (!parse_long(rest.substr(c2 + 1), g.count) || g.count < 1)
    throw InputError("sweep", "grid", spec, "COUNT must be a whole number >= 1");
  return g;
}

RandomAxis parse_random_axis(const std::string& spec) {
  const char* shape = "expected KEY=uniform(A,B) or KEY=normal(MU,SIGMA), e.g. crane.m4=uniform(100,1000)";
  RandomAxis r;
  std::string rest;
  if (!split_key(spec, r.key, rest)) throw InputError("sweep", "random", spec, shape);
  const auto open = rest.find('(');
  const auto comma = rest.find(',');
  if (open == std::string::npos || comma == std::string::npos || comma < open ||
      rest.back() != ')')
    throw InputError("sweep", "random", spec, shape);
  const std::string name = trim(std::string_view(rest).substr(0, open));
  if (name == "uniform") r.distribution = Distribution::uniform;
  else if (name == "normal") r.distribution = Distribution::normal;
  else throw InputError("sweep", "random", spec, "unknown distribution (known: uniform, normal)");
  if (!parse_double(rest.substr(open + 1, comma - open - 1), r.a) ||
      !parse_double(rest.substr(comma + 1, rest.size() - comma - 2), r.b))
    throw InputError("sweep", "random", spec, "the two parameters must be finite numbers");
  if (r.distribution == Distribution::uniform && r.a > r.b)
    throw InputError("sweep", "random", spec, "uniform(A,B) needs A <= B");
  if (r.distribution == Distribution::normal && r.b < 0.0)
    throw InputError("sweep", "random", spec, "normal(MU,SIGMA) needs SIGMA >= 0");
  return r;
}

void parse_shard(const std::string& spec, long& index, long& count) {
  const auto slash = spec.find('/');
  if (slash == std::string::npos || !parse_long(spec.substr(0, slash), index) ||
      !parse_long(spec.substr(slash + 1), count))
    throw InputError("sweep", "shard", spec, "expected I/N, e.g. 0/4 (0-based: 0 <= I < N)");
  if (count < 1 || index < 0 || index >= count)
    throw InputError("sweep", "shard", spec, "needs N >= 1 and 0 <= I < N (shards are 0-based)");
}

}  // namespace jibsim::sweep
