// `norm <= limit` decided on the squared norm, with the same answer as taking the root: IEEE's
// square root is correctly rounded, so it is monotone, and sqrt(q) <= limit exactly when q is at
// most the largest double whose root rounds to at most `limit`. A sub-step's speed cap,
// acceleration cap and sampling rule each skip a square root with it (RB 25: about 5 % faster).
#pragma once

namespace swarmsweep::world {

class NormBound {
 public:
  explicit NormBound(double limit);
  // sqrt(squared_norm) <= limit, and sqrt(squared_norm) > limit; both false for NaN, as with the root.
  bool within(double squared_norm) const { return squared_norm <= max_squared_; }
  bool exceeds(double squared_norm) const { return squared_norm > max_squared_; }

 private:
  double max_squared_;
};

// NormBound(limit) for the limit asked last: the world asks with the same few ranges every step.
class RememberedBound {
 public:
  const NormBound& of(double limit) {
    if (!(limit == limit_)) {  // a NaN limit is worked out again each time (it never happens)
      bound_ = NormBound(limit);
      limit_ = limit;
    }
    return bound_;
  }

 private:
  double limit_ = -1;
  NormBound bound_{-1};
};

}  // namespace swarmsweep::world
