#include "roa/iterate.hpp"

#include "emit/numbers.hpp"

namespace tfgen::roa {

Search search_V(const ClosedLoop&, const GiNaC::ex&, int, int, int, const std::string&) {
  throw InputError("--degree: the V-s iteration is not available yet");
}

}  // namespace tfgen::roa
