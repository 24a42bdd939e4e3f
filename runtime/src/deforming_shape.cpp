// Keyframed sphere-mesh (see deforming_shape.h).

#include "spheremesh/deforming_shape.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "spheremesh/error.h"

namespace spheremesh {

DeformingShape::DeformingShape(SphereMesh mesh, std::vector<SphereKeyframe> keys, bool loop)
    : mesh_(std::move(mesh)), keys_(std::move(keys)), loop_(loop) {
  validateOrThrow(mesh_, "deforming shape");
  if (mesh_.empty()) throw Error("deforming shape: the mesh has no spheres");
  if (keys_.empty()) throw Error("deforming shape: no keyframes");
  for (size_t k = 0; k < keys_.size(); ++k) {
    const SphereKeyframe& key = keys_[k];
    std::string where = "deforming shape: keyframe " + std::to_string(k);
    if (!std::isfinite(key.time)) throw Error(where + ": time is not finite");
    if (k > 0 && !(key.time > keys_[k - 1].time))
      throw Error(where + ": times must increase strictly");
    if (key.spheres.size() != mesh_.spheres.size())
      throw Error(where + ": has " + std::to_string(key.spheres.size()) + " spheres, the mesh " +
                  std::to_string(mesh_.spheres.size()));
    SphereMesh check = mesh_;
    check.spheres = key.spheres;
    validateOrThrow(check, where);
  }
}

std::vector<Sphere> DeformingShape::spheresAt(double t) const {
  if (keys_.size() == 1) return keys_[0].spheres;
  double t0 = keys_.front().time, t1 = keys_.back().time;
  if (loop_) {
    t = std::fmod(t - t0, t1 - t0);
    if (t < 0) t += t1 - t0;
    t += t0;
  }
  t = std::clamp(t, t0, t1);
  // First key with time > t (the last interval for t == t1).
  auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                             [](double v, const SphereKeyframe& k) { return v < double(k.time); });
  size_t hi = std::clamp<size_t>(size_t(it - keys_.begin()), 1, keys_.size() - 1);
  const SphereKeyframe &a = keys_[hi - 1], &b = keys_[hi];
  float s = float((t - double(a.time)) / double(b.time - a.time));
  std::vector<Sphere> out(a.spheres.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].center = a.spheres[i].center + s * (b.spheres[i].center - a.spheres[i].center);
    out[i].radius =
        std::max(0.0f, a.spheres[i].radius + s * (b.spheres[i].radius - a.spheres[i].radius));
  }
  return out;
}

SphereMesh DeformingShape::meshAt(double t) const {
  SphereMesh m = mesh_;
  m.spheres = spheresAt(t);
  return m;
}

}  // namespace spheremesh
