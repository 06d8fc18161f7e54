#include "imav_sim/physics.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

namespace imav::sim {
namespace {

constexpr int kMaxContacts = 8;

void InitOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

// What a façade contact at `p` touched: a painted frame bar or plain wall.
std::string FacadeKind(const Arena& arena, const Eigen::Vector3d& p) {
  constexpr double kMargin = 0.02;  // the hull's corner may touch just beside the painted band
  for (const Landmark* lm : arena.Landmarks()) {
    for (const FacadeRect& bar : lm->bars) {
      if (p.y() >= bar.y0 - kMargin && p.y() <= bar.y1 + kMargin && p.z() >= bar.z0 - kMargin &&
          p.z() <= bar.z1 + kMargin) {
        return lm->id + "_frame";
      }
    }
  }
  return "wall";
}

}  // namespace

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& r) {
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

struct Physics::Impl {
  struct Solid {
    dGeomID geom;
    std::string name;
    std::string kind;  // "wall", "roof" or "facade" (classified per contact point)
  };
  dWorldID world = nullptr;
  dBodyID body = nullptr;
  dGeomID hull = nullptr;
  dGeomID ground = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<Solid> solids;
  std::set<int> touching;  // solids (index, -1 = ground) in contact in the last step
  const Arena* arena = nullptr;
};

Physics::Physics(const Arena& arena, const AirframeParams& params, double step_s)
    : impl_(std::make_unique<Impl>()), params_(params), step_s_(step_s) {
  InitOdeOnce();
  Impl& m = *impl_;
  m.arena = &arena;
  m.world = dWorldCreate();
  dWorldSetGravity(m.world, 0, 0, -params.gravity);
  dWorldSetERP(m.world, 0.2);
  dWorldSetCFM(m.world, 1e-6);
  dWorldSetAutoDisableFlag(m.world, 0);

  m.body = dBodyCreate(m.world);
  const Eigen::Vector3d& s = params.hull_size;
  dMass mass;
  dMassSetBoxTotal(&mass, params.mass, s.x(), s.y(), s.z());
  dBodySetMass(m.body, &mass);
  inertia_ = {mass.I[0], mass.I[5], mass.I[10]};
  dBodySetGyroscopicMode(m.body, 1);

  m.hull = dCreateBox(nullptr, s.x(), s.y(), s.z());
  dGeomSetBody(m.hull, m.body);
  m.ground = dCreatePlane(nullptr, 0, 0, 1, 0);
  for (const Box& b : arena.solids) {
    const Eigen::Vector3d size = b.max - b.min, centre = (b.max + b.min) / 2;
    dGeomID g = dCreateBox(nullptr, size.x(), size.y(), size.z());
    dGeomSetPosition(g, centre.x(), centre.y(), centre.z());
    const std::string kind = b.name.rfind("facade", 0) == 0 ? "facade" : b.name == "roof" ? "roof" : "wall";
    m.solids.push_back({g, b.name, kind});
  }
  m.contacts = dJointGroupCreate(0);
  SetPose(Eigen::Vector3d(0, 0, s.z() / 2), Eigen::Quaterniond::Identity());
}

Physics::~Physics() {
  Impl& m = *impl_;
  dJointGroupDestroy(m.contacts);
  for (auto& s : m.solids) dGeomDestroy(s.geom);
  dGeomDestroy(m.ground);
  dGeomDestroy(m.hull);
  dBodyDestroy(m.body);
  dWorldDestroy(m.world);
}

void Physics::SetPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  Impl& m = *impl_;
  dBodySetPosition(m.body, position.x(), position.y(), position.z());
  const Eigen::Quaterniond q = orientation.normalized();
  const dReal wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(m.body, wxyz);
  dBodySetLinearVel(m.body, 0, 0, 0);
  dBodySetAngularVel(m.body, 0, 0, 0);
  m.touching.clear();
  touching_ground_ = false;
}

void Physics::Step(double thrust, const Eigen::Vector3d& torque_body, std::vector<ContactBegin>* begun) {
  Impl& m = *impl_;
  const dReal* v = dBodyGetLinearVel(m.body);
  const Eigen::Vector3d vel(v[0], v[1], v[2]);
  const double speed_h = std::hypot(vel.x(), vel.y());
  const double k_h = params_.drag_linear + params_.drag_quadratic * speed_h;
  dBodyAddForce(m.body, -params_.mass * k_h * vel.x(), -params_.mass * k_h * vel.y(),
                -params_.mass * params_.drag_vertical * vel.z());
  dBodyAddRelForce(m.body, 0, 0, thrust);
  dBodyAddRelTorque(m.body, torque_body.x(), torque_body.y(), torque_body.z());

  // Contacts: the hull against the floor and every solid (a dozen boxes: no space needed).
  std::set<int> touching;
  dContact contact[kMaxContacts];
  auto collide = [&](dGeomID other, int index) {
    const int n = dCollide(m.hull, other, kMaxContacts, &contact[0].geom, sizeof(dContact));
    if (n == 0) return;
    touching.insert(index);
    double impact = 0.0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    std::string facade_kind = "wall";
    for (int i = 0; i < n; ++i) {
      dContact& c = contact[i];
      c.surface.mode = dContactBounce | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = params_.contact_friction;
      c.surface.bounce = params_.contact_bounce;
      c.surface.bounce_vel = 0.05;
      c.surface.soft_erp = 0.5;
      c.surface.soft_cfm = 1e-5;
      dJointAttach(dJointCreateContact(m.world, m.contacts, &c), m.body, nullptr);
      dVector3 pv;
      dBodyGetPointVel(m.body, c.geom.pos[0], c.geom.pos[1], c.geom.pos[2], pv);
      const double along = std::abs(pv[0] * c.geom.normal[0] + pv[1] * c.geom.normal[1] + pv[2] * c.geom.normal[2]);
      const Eigen::Vector3d p(c.geom.pos[0], c.geom.pos[1], c.geom.pos[2]);
      if (i == 0 || along > impact) {
        impact = along;
        point = p;
      }
      // A touch of the painted band anywhere in the contact makes it a frame collision.
      if (index >= 0 && m.solids[index].kind == "facade" && facade_kind == "wall") facade_kind = FacadeKind(*m.arena, p);
    }
    if (begun && !m.touching.count(index)) {
      ContactBegin b;
      b.impact_speed = impact;
      b.point = point;
      if (index < 0) {
        b.with = b.solid = "ground";
      } else {
        const Impl::Solid& s = m.solids[index];
        b.solid = s.name;
        b.with = s.kind == "facade" ? facade_kind : s.kind;
      }
      begun->push_back(b);
    }
  };
  collide(m.ground, -1);
  for (size_t i = 0; i < m.solids.size(); ++i) collide(m.solids[i].geom, static_cast<int>(i));

  dWorldStep(m.world, step_s_);
  dJointGroupEmpty(m.contacts);
  m.touching = std::move(touching);
  touching_ground_ = m.touching.count(-1) > 0;
}

BodyState Physics::State() const {
  const Impl& m = *impl_;
  BodyState s;
  const dReal* p = dBodyGetPosition(m.body);
  const dReal* q = dBodyGetQuaternion(m.body);
  const dReal* v = dBodyGetLinearVel(m.body);
  const dReal* w = dBodyGetAngularVel(m.body);
  s.position = {p[0], p[1], p[2]};
  s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  s.velocity = {v[0], v[1], v[2]};
  s.angular_velocity = s.orientation.conjugate() * Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

}  // namespace imav::sim
