#include "roa/certificate.hpp"

namespace tfgen::roa {
namespace {

using J = nlohmann::ordered_json;

std::string str(const GiNaC::ex& e, const ClosedLoop& cl) {
  return convex::poly_string(convex::terms_of(e, cl.xp()), cl.names());
}

J basis_json(const std::vector<Mono>& z, const ClosedLoop& cl) {
  J b = J::array();
  for (const auto& m : z) b.push_back(convex::mono_str(m, cl.names()));
  return b;
}

J gram_json(const RatMatrix& G) {
  J g = J::array();
  for (const auto& row : G) {
    g.push_back(J::array());
    for (const auto& v : row) g.back().push_back(convex::rat_str(v));
  }
  return g;
}

J block_json(const Block& b, const ClosedLoop& cl, bool weight) {
  J j;
  if (weight) j["weight"] = b.weight;
  j["basis"] = basis_json(b.basis, cl);
  j["gram"] = gram_json(b.gram);
  return j;
}

}  // namespace

J certificate_json(const ClosedLoop& cl, const RoaCertificate& c, const J& summary) {
  J j;
  j["kind"] = "region_of_attraction";
  j["problem"] = cl.pr.name;
  j["states"] = cl.pr.states;
  J ps = J::array(), boxes = J::object();
  for (const auto& p : cl.pr.parameters) ps.push_back(p.name), boxes[p.name] = {convex::rat_str(p.lo), convex::rat_str(p.hi)};
  j["parameters"] = ps;
  j["parameter_boxes"] = boxes;
  j["inputs"] = cl.pr.inputs;
  J u = J::array(), F = J::array();
  for (const auto& e : cl.u) u.push_back(str(e, cl));
  for (const auto& e : cl.F) F.push_back(str(e, cl));
  j["u"] = u;
  j["closed_loop"] = cl.source;
  j["F"] = F;
  j["V"] = str(c.V, cl);
  j["gamma"] = convex::rat_str(c.gamma);
  j["d"] = c.d;
  j["lambda"] = str(c.lambda, cl);
  j["blocks"] = J::array();
  for (const auto& b : c.blocks) j["blocks"].push_back(block_json(b, cl, true));
  j["V_positive"] = block_json(c.v_positive.front(), cl, false);
  J local = block_json(c.vdot_local.front(), cl, false);
  local = J{{"degree", c.local_degree}, {"basis", local["basis"]}, {"gram", local["gram"]}};
  if (c.vdot_local.size() > 1) {
    local["multipliers"] = J::array();
    for (std::size_t k = 1; k < c.vdot_local.size(); ++k) local["multipliers"].push_back(block_json(c.vdot_local[k], cl, true));
  }
  j["Vdot_local"] = local;
  j["summary"] = summary;
  return j;
}

}  // namespace tfgen::roa
