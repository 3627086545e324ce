// The contact law evaluated four contacts at a time (engine/src/contact_lanes.hpp) against the reference
// evaluateContact: the same forces and histories to rounding (the compiler may fuse multiply-adds differently
// in the two), and bitwise the same result for a contact whichever lane it is in and whatever its neighbours.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "../engine/src/contact_lanes.hpp"  // internal to the engine
#include "cubepack/contact_model.hpp"

namespace cubepack {
namespace {

struct Contact {
  Vec3 normal;
  double overlap, R_bar, m_bar;
  Vec3 v_rel, w_rel, history;
  double damping;  // the dashpots' factor: 1 (element scope) or a share of a body pair
};

std::vector<Contact> randomContacts(int count) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Contact> out(count);
  for (int i = 0; i < count; ++i) {
    Contact& c = out[i];
    c.normal = Vec3(u(rng), u(rng), u(rng)).normalized();
    c.overlap = 2e-5 * (1.01 + u(rng));
    c.R_bar = 8e-4;
    c.m_bar = 1e-3;
    // Approaching and separating, sliding and sticking, rolling and not, with and without history.
    c.v_rel = Vec3(u(rng), u(rng), u(rng)) * (i % 3 == 0 ? 1.0 : 0.01);
    c.w_rel = i % 5 == 0 ? Vec3(Vec3::Zero()) : Vec3(Vec3(u(rng), u(rng), u(rng)) * 10);
    c.history = i % 4 == 0 ? Vec3(Vec3::Zero()) : Vec3(Vec3(u(rng), u(rng), u(rng)) * (i % 2 ? 1e-5 : 1e-7));
    c.damping = i % 6 == 0 ? 1.0 : 0.5 * (1.01 + u(rng));
  }
  return out;
}

struct Result {
  double f[3], m[3], t[3];
};

Result inLane(const std::vector<Contact>& all, int i, int lane, int shift, const PairParameters& p, double dt) {
  ContactLanes k;
  for (int l = 0; l < 4; ++l) {
    const Contact& c = all[l == lane ? i : (i + 7 * l + shift) % all.size()];
    k.set(l, c.normal, c.overlap, c.R_bar, c.m_bar, c.v_rel, c.w_rel, c.history, c.damping);
  }
  ContactLanesOut o;
  evaluateContactLanes(k, p, dt, o);
  return {{o.fx[lane], o.fy[lane], o.fz[lane]}, {o.mx[lane], o.my[lane], o.mz[lane]}, {k.tx[lane], k.ty[lane], k.tz[lane]}};
}

TEST(ContactLanes, AgreeWithTheReferenceLawAndDoNotDependOnTheLane) {
  Material material;
  material.sliding_friction = 1.0;
  for (const bool total : {false, true}) {
    PairParameters p = pairParameters(material, material);
    p.coulomb_on_total_normal = total;
    const double dt = 1e-5;
    const std::vector<Contact> contacts = randomContacts(400);
    for (int i = 0; i < static_cast<int>(contacts.size()); ++i) {
      const Result first = inLane(contacts, i, 0, 0, p, dt);
      for (int lane = 1; lane < 4; ++lane) {
        const Result other = inLane(contacts, i, lane, 3 * lane, p, dt);
        EXPECT_EQ(std::memcmp(&first, &other, sizeof first), 0) << "contact " << i << " lane " << lane;
      }
      const Contact& c = contacts[i];
      ContactKinematics k;
      k.normal = c.normal;
      k.overlap = c.overlap;
      k.R_bar = c.R_bar;
      k.m_bar = c.m_bar;
      k.v_rel = c.v_rel;
      k.w_rel = c.w_rel;
      k.damping = c.damping;
      Vec3 history = c.history;
      const ContactForce f = evaluateContact(k, p, dt, history);
      const double scale_f = f.force.norm() + 1e-300, scale_t = history.norm() + 1e-300;
      const double scale_m = f.rolling_torque.norm() + 1e-300;
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(first.f[a], f.force[a], 1e-12 * scale_f) << "contact " << i;
        EXPECT_NEAR(first.t[a], history[a], 1e-12 * scale_t) << "contact " << i;
        EXPECT_NEAR(first.m[a], f.rolling_torque[a], 1e-12 * scale_m) << "contact " << i;
      }
    }
  }
}

}  // namespace
}  // namespace cubepack
