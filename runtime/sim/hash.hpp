// 64-bit FNV-1a over length-prefixed fields: the compile cache's key and a
// sharded sweep's identity (sim/shard.hpp). Not a security hash.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace tfgen::rt {

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  }
  void field(const std::string& s) {
    bytes(std::to_string(s.size()) + ':');
    bytes(s);
  }
  std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

}  // namespace tfgen::rt
