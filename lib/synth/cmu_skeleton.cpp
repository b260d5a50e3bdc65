// The CMU subject-35 topology (the CMU database's standard 30-bone Vicon skeleton:
// names, dofs, limits, :bonedata order and hierarchy) with proportions of our own: by
// default a 1.75 m adult (other subjects scale its segments, subject.h), legs and spine
// straight in the rest pose, arms out sideways (T-pose). Lengths are in ASF units with the CMU convention `:units length 0.45`
// (1 unit = 1/0.45 inch = 0.056444 m), so numbers are on the same scale as CMU files.
#include <cmath>
#include <string>

#include "synth/gait.h"
#include "synth/subject.h"
#include "util/error.h"

namespace tclvm::synth {

namespace {

using mocap::Bone;
using mocap::Skeleton;
using Limits = std::vector<std::pair<double, double>>;

struct BoneSpec {
  const char* name;
  Eigen::Vector3d direction;  // need not be unit: normalised below
  double length_m;
  Eigen::Vector3d axis;       // degrees, XYZ
  std::vector<std::string> dofs;
  Limits limits;
};

// Left side; the right side mirrors x (and the signs of the axis angles about Y and Z).
std::vector<BoneSpec> specs() {
  const Limits spine{{-20, 45}, {-30, 30}, {-30, 30}};
  return {
      {"lhipjoint", {0.088, -0.075, 0.015}, 0, {0, 0, 0}, {}, {}},
      {"lfemur", {0, -1, 0}, kThighMetres, {0, 0, 0}, {"rx", "ry", "rz"}, {{-160, 20}, {-70, 70}, {-60, 70}}},
      {"ltibia", {0, -1, 0}, kShankMetres, {0, 0, 0}, {"rx"}, {{-10, 170}}},
      {"lfoot", {0, -kFootDrop, std::sqrt(1 - kFootDrop * kFootDrop)}, kFootMetres, {0, 0, 0}, {"rx", "rz"},
       {{-45, 90}, {-70, 20}}},
      {"ltoes", {0, 0, 1}, kToesMetres, {0, 0, 0}, {"rx"}, {{-90, 20}}},
      {"rhipjoint", {}, 0, {}, {}, {}},
      {"rfemur", {}, 0, {}, {}, {{-160, 20}, {-70, 70}, {-70, 60}}},
      {"rtibia", {}, 0, {}, {}, {{-10, 170}}},
      {"rfoot", {}, 0, {}, {}, {{-45, 90}, {-20, 70}}},
      {"rtoes", {}, 0, {}, {}, {{-90, 20}}},
      {"lowerback", {0, 1, -0.04}, 0.11, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"upperback", {0, 1, 0.01}, 0.11, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"thorax", {0, 1, 0.03}, 0.11, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"lowerneck", {0, 1, 0.08}, 0.085, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"upperneck", {0, 1, -0.06}, 0.085, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"head", {0, 1, 0}, 0.10, {0, 0, 0}, {"rx", "ry", "rz"}, spine},
      {"lclavicle", {0.9, 0.25, -0.2}, 0.17, {0, 0, 0}, {"ry", "rz"}, {{-20, 10}, {0, 20}}},
      {"lhumerus", {1, 0, 0}, 0.29, {0, 0, 0}, {"rx", "ry", "rz"}, {{-60, 90}, {-90, 90}, {-90, 90}}},
      // Elbow flexion is rx: the axis turns the local x onto the elbow's hinge axis.
      {"lradius", {1, 0, 0}, 0.255, {0, 0, -90}, {"rx"}, {{-10, 170}}},
      {"lwrist", {1, 0, 0}, 0.05, {0, 0, 0}, {"ry"}, {{-180, 0}}},
      {"lhand", {1, 0, 0}, 0.04, {0, 0, 0}, {"rx", "rz"}, {{-90, 90}, {-45, 45}}},
      {"lfingers", {1, 0, 0}, 0.045, {0, 0, 0}, {"rx"}, {{0, 90}}},
      {"lthumb", {1, 0, 1}, 0.035, {0, 0, 0}, {"rx", "rz"}, {{-45, 45}, {-45, 45}}},
      {"rclavicle", {}, 0, {}, {}, {{-10, 20}, {-20, 0}}},
      {"rhumerus", {}, 0, {}, {}, {{-90, 60}, {-90, 90}, {-90, 90}}},
      {"rradius", {}, 0, {}, {}, {{-10, 170}}},
      {"rwrist", {}, 0, {}, {}, {{-180, 0}}},
      {"rhand", {}, 0, {}, {}, {{-90, 90}, {-45, 45}}},
      {"rfingers", {}, 0, {}, {}, {{0, 90}}},
      {"rthumb", {}, 0, {}, {}, {{-45, 45}, {-45, 45}}},
  };
}

// The scale of bone `name` for `body`: stature, then the segment group's factor.
double segment_scale(const std::string& name, const BodyProportions& body) {
  const double s = body.stature_metres / kReferenceStatureMetres;
  const std::string n = name.substr(1);  // without the side letter
  if (n == "femur") return s * body.leg * 2 * body.thigh_share;
  if (n == "tibia") return s * body.leg * 2 * (1 - body.thigh_share);
  if (n == "foot" || n == "toes") return s * body.foot;
  if (n == "clavicle") return s * body.shoulders;
  if (n == "humerus" || n == "radius" || n == "wrist" || n == "hand" || n == "fingers" || n == "thumb")
    return s * body.arms;
  return s * body.trunk;  // lowerback ... head
}

}  // namespace

Skeleton cmu_topology_skeleton(const BodyProportions& body) {
  if (!(body.stature_metres >= 1.0 && body.stature_metres <= 2.5))
    throw Error("cmu_topology_skeleton: stature_metres must be in [1, 2.5], got " + std::to_string(body.stature_metres));
  for (double f : {body.leg, body.foot, body.trunk, body.arms, body.hip_width, body.shoulders})
    if (!(f >= 0.7 && f <= 1.3)) throw Error("cmu_topology_skeleton: segment factors must be in [0.7, 1.3], got " + std::to_string(f));
  if (!(body.thigh_share >= 0.4 && body.thigh_share <= 0.6))
    throw Error("cmu_topology_skeleton: thigh_share must be in [0.4, 0.6], got " + std::to_string(body.thigh_share));
  Skeleton s;
  s.name = "tclvm-generated";
  s.length_unit = 0.45;
  s.mass_unit = 1.0;
  s.angles_in_degrees = true;
  s.root_order = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  s.root_axis = "XYZ";
  auto all = specs();
  for (auto& b : all) b.length_m *= segment_scale(b.name, body);
  // The hip-joint offset (pelvis centre -> hip centre) in metres is its direction.
  const double stature = body.stature_metres / kReferenceStatureMetres;
  all[0].direction = all[0].direction.cwiseProduct(Eigen::Vector3d(body.hip_width, 1, 1)) * stature;
  all[0].length_m = all[0].direction.norm();
  // Mirror the left side into the right-side entries that only carry their limits.
  auto mirror = [&](int left, int right) {
    BoneSpec& r = all[right];
    const BoneSpec& l = all[left];
    r.direction = {-l.direction.x(), l.direction.y(), l.direction.z()};
    r.length_m = l.length_m;
    r.axis = {l.axis.x(), -l.axis.y(), -l.axis.z()};
    r.dofs = l.dofs;
  };
  for (int k = 0; k < 5; ++k) mirror(k, 5 + k);
  for (int k = 0; k < 7; ++k) mirror(16 + k, 23 + k);
  for (size_t b = 0; b < all.size(); ++b) {
    Bone bone;
    bone.id = static_cast<int>(b) + 1;
    bone.name = all[b].name;
    bone.direction = all[b].direction.normalized();
    bone.length = all[b].length_m / kMetresPerUnit;
    bone.axis = all[b].axis;
    bone.axis_order = "XYZ";
    bone.dofs = all[b].dofs;
    bone.limits = all[b].limits;
    s.bones.push_back(bone);
  }
  // :hierarchy of CMU subject 35.
  const std::vector<std::pair<const char*, std::vector<const char*>>> hierarchy{
      {"root", {"lhipjoint", "rhipjoint", "lowerback"}},
      {"lhipjoint", {"lfemur"}}, {"lfemur", {"ltibia"}}, {"ltibia", {"lfoot"}}, {"lfoot", {"ltoes"}},
      {"rhipjoint", {"rfemur"}}, {"rfemur", {"rtibia"}}, {"rtibia", {"rfoot"}}, {"rfoot", {"rtoes"}},
      {"lowerback", {"upperback"}}, {"upperback", {"thorax"}},
      {"thorax", {"lowerneck", "lclavicle", "rclavicle"}},
      {"lowerneck", {"upperneck"}}, {"upperneck", {"head"}},
      {"lclavicle", {"lhumerus"}}, {"lhumerus", {"lradius"}}, {"lradius", {"lwrist"}},
      {"lwrist", {"lhand", "lthumb"}}, {"lhand", {"lfingers"}},
      {"rclavicle", {"rhumerus"}}, {"rhumerus", {"rradius"}}, {"rradius", {"rwrist"}},
      {"rwrist", {"rhand", "rthumb"}}, {"rhand", {"rfingers"}}};
  auto index = [&](const char* name) {
    for (size_t b = 0; b < s.bones.size(); ++b)
      if (s.bones[b].name == name) return static_cast<int>(b);
    return -1;
  };
  for (const auto& [parent, children] : hierarchy) {
    const int p = std::string(parent) == "root" ? -1 : index(parent);
    for (const char* c : children) {
      const int ci = index(c);
      s.bones[ci].parent = p;
      if (p < 0) s.root_children.push_back(ci);
      else s.bones[p].children.push_back(ci);
    }
  }
  return s;
}

}  // namespace tclvm::synth
