// The reference of `tfsim strict`: y_r and its derivatives y_r', ..., y_r^(n)
// in closed form (the design needs them exactly, spec section 1: "y_r, ẏ_r,
// …, y_r^(n) known and bounded"):
//   step:A,T           A through (1/(T s + 1))^(n+1): y_r(0) = 0, smooth to order n
//   sin:A,w[,phase]    A sin(w t + phase)
//   sin:A1,w1+sin:A2,w2+...   a sum of those
#pragma once

#include <string>
#include <vector>

namespace tfgen::rt::strict {

struct Sine {
  double A = 0, w = 0, phase = 0;
};

class Reference {
 public:
  // BadInput (sim/parse.hpp) "--reference: ..." on anything else. n: the
  // derivatives wanted (the plant's order).
  Reference(const std::string& text, int n);

  int n() const { return n_; }
  const std::string& text() const { return text_; }
  // yr[0..n] = y_r(t), y_r'(t), ..., y_r^(n)(t).
  void eval(double t, double* yr) const;

 private:
  void step(double t, double* yr) const;
  std::string text_;
  int n_;
  bool is_step_ = false;
  double A_ = 0, T_ = 1;  // the step
  std::vector<Sine> sines_;
};

}  // namespace tfgen::rt::strict
