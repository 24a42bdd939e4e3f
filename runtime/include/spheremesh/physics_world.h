#pragma once
/// @file physics_world.h
/// A simulation world: sphere-mesh rigid bodies (static, kinematic, dynamic), cloths and
/// deforming (animated) sphere-mesh colliders, stepped at a fixed time step with substeps by
/// extended position-based dynamics: Macklin et al. 2016 ("XPBD") and 2019 ("Small Steps in
/// Physics Simulation") for particles, Müller et al. 2020 ("Detailed Rigid Body Simulation with
/// Extended Position Based Dynamics") for rigid bodies and contacts, Macklin et al. 2014
/// ("Unified Particle Physics for Real-Time Applications", section 6.1) for particle friction.
///
/// Narrow phase (until a shared contact-manifold API exists): contacts are found once per step
/// with a speculative margin and re-evaluated in every substep against the tangent plane found
/// at detection, moving with the body (Müller et al. 2020, section 3.5). The contacts of one
/// body against one other thing form a group; a substep skips a contact, or a whole group, when
/// a bound on the two bodies' relative motion since it was last evaluated shows its gap cannot
/// have closed (the same result as evaluating it, for less). Contacts are corrected one after the
/// other, each measured at the pose its predecessors left (Gauss-Seidel), and static friction
/// undoes a contact point's tangential slip since the start of the substep in which it touched
/// (or last slid), so that what the other contacts' corrections push along over the substeps is
/// undone too and a resting stack does not creep; that reference is carried from step to step
/// while the same features stay in touch (not across a turn of the bodies, which would make
/// rolling slip), so the slip a step leaves is undone in the next, and a pile comes to rest and
/// sleeps. Its cone is the group's (the contacts stick while what they need adds up to mu_s
/// times the group's normal correction). Dynamic friction, in the velocity solve, is capped at
/// mu_d times the contact's normal impulse of both solves. Rolling resistance (a lever arm,
/// RigidBodyDef::rollingResistance) undoes the bodies' relative turn about axes in the contact
/// plane in the position solve, as far as arm times the normal correction allows, from its own
/// reference, carried likewise: a body holds on a slope below atan(arm / R) and rolls slower above
/// it by the torque arm x normal force. An overlap that a
/// step starts with (bodies created into each other or the ground) is taken out at no more than
/// maxDepenetrationSpeed over the substeps, not at once: corrected at a corner in one substep it
/// turned bodies about that corner and threw them. The speculative margin of a pair is the larger
/// of their relative speed and either one's own speed, times the step (plus their turns).
///  - Body vs ground plane: the body's sphere-mesh spheres. The solid is the union of the convex
///    hulls of its corner spheres, so its support point along -n is at a corner sphere: testing
///    every corner sphere is exact and gives the whole manifold of a resting face.
///  - Body vs body, both small shapes of spheres and round cones only (no triangles): each
///    body's corner spheres against each primitive of the other within reach, plus, per pair
///    of cones, their exact closest approach where it lies inside both axes (closed form), both
///    ways (each body's sphere against the other's tangent plane). The gap of a pair of cones is
///    convex over the two axis parameters, so these cover every pair's minimum: exact.
///  - Body vs body otherwise (and vs static scenery): the collision spheres of each (its spheres
///    plus interpolated spheres sampled along segments and over triangles, RigidBody::samples)
///    against the other's exact signed distance, both ways. Sampling misses at most the valley
///    depth between neighbouring samples (3% of the local radius at the default spacing) in
///    edge-on-edge contacts; face contacts are exact.
///  - Body vs deforming collider: the body's collision spheres against the collider's exact
///    distance at the end of the step; in each substep the tangent plane is moved back along the
///    collider's surface velocity there, which also drives friction and restitution.
///  - Cloth particle (a sphere of the cloth thickness) vs any body or deforming collider: the
///    exact distance and normal of the nearest primitive, searched among candidates gathered once
///    per step for each run of 8 particles; against the ground and static bodies the contact is
///    a fixed world plane for the step.
/// Everything runs on one thread in a fixed order, so equal inputs give bit-identical states.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <tuple>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "spheremesh/cloth.h"
#include "spheremesh/deforming_shape.h"
#include "spheremesh/fixed_step.h"
#include "spheremesh/rigid_body.h"
#include "spheremesh/shape.h"

namespace spheremesh {

/// One contact point between two bodies (pair_query.h).
struct Contact;

/// World-wide settings; the defaults simulate metres, kilograms and seconds under Earth gravity.
struct PhysicsSettings {
  glm::vec3 gravity{0.0f, -9.81f, 0.0f};  ///< m/s^2.
  float timeStep = 1.0f / 60.0f;          ///< Fixed step, seconds, finite and > 0.
  int substeps = 10;                      ///< XPBD substeps per step, in [1, 1000].
  int maxStepsPerUpdate = 8;              ///< update() takes at most this many steps per call.
  bool groundPlane = true;                ///< A static plane dot(groundNormal, x) = groundHeight.
  glm::vec3 groundNormal{0.0f, 1.0f, 0.0f};  ///< Non-zero (normalised at construction).
  float groundHeight = 0.0f;                 ///< Plane offset along the normal, m.
  float groundStaticFriction = 0.6f;         ///< Coefficient, combined with the body's.
  float groundDynamicFriction = 0.4f;        ///< Coefficient, combined with the body's.
  float groundRestitution = 0.0f;            ///< Combined with the body's (the larger wins).
  float groundRollingResistance =
      0.0f;                     ///< Lever arm, m, >= 0, added to the body's (RigidBodyDef).
  float contactMargin = 0.01f;  ///< Extra speculative detection distance, m, >= 0.
  /// Speed, m/s, >= 0, that a body and what it touched in a substep (a body, the ground, a
  /// collider) may separate at after it without being slowed; faster, as from pushing an overlap
  /// apart, is cut to it (or to the restitution target when that is higher). Below it the
  /// contact velocity solve only pushes; 0 brings every touching contact to rest (or to its
  /// bounce), which lets resting stacks creep.
  float maxSeparationSpeed = 0.05f;
  /// How fast, m/s, an overlap that a step starts with (bodies created or teleported into each
  /// other or the ground, an impact faster than the detection caught) is taken out; > 0, +inf
  /// for at once. Depth that the step's own motion adds is corrected in full whatever this is,
  /// and so is all overlap with a deforming collider (its motion makes it). A body with overlap
  /// left after the step does not fall asleep.
  float maxDepenetrationSpeed = 1.0f;
  /// Speed caps, m/s and rad/s: no body or particle moves faster, which keeps any input finite
  /// and bounds tunnelling: a body is caught by a surface it approaches at up to maxLinearSpeed
  /// since detection looks |v| dt ahead.
  float maxLinearSpeed = 100.0f;
  float maxAngularSpeed = 100.0f;  ///< rad/s (see maxLinearSpeed).
  float sleepLinearSpeed = 0.05f;  ///< Bodies slower than this (m/s)...
  float sleepAngularSpeed = 0.1f;  ///< ...and this (rad/s)...
  float timeToSleep = 0.5f;        ///< ...for this long (s), with their whole island, sleep.
};

/// Handle of a body in a PhysicsWorld (bodies are never removed, so handles stay valid).
struct RigidBodyId {
  uint32_t index = UINT32_MAX;  ///< Position in creation order.
  /// True for a handle that came from createBody().
  bool valid() const { return index != UINT32_MAX; }
};
/// Handle of a cloth in a PhysicsWorld.
struct ClothId {
  uint32_t index = UINT32_MAX;  ///< Position in creation order.
  /// True for a handle that came from createCloth().
  bool valid() const { return index != UINT32_MAX; }
};
/// Handle of a deforming collider in a PhysicsWorld.
struct ColliderId {
  uint32_t index = UINT32_MAX;  ///< Position in creation order.
  /// True for a handle that came from createDeformingCollider().
  bool valid() const { return index != UINT32_MAX; }
};

/// A kinematic deforming sphere-mesh collider: pushes cloth and dynamic bodies with the velocity
/// of its surface, moves by its animation only. The animation is taken in the world's
/// coordinates at the collider's creation and shifted by every later PhysicsWorld::shiftOrigin()
/// (so one clip given to colliders created on either side of a shift plays in two places).
struct DeformingColliderDef {
  std::shared_ptr<const DeformingShape> animation;  ///< Required.
  double timeOffset = 0.0;                          ///< Animation time at world time 0, s.
  float staticFriction = 0.6f;     ///< Coefficient, combined with the cloth's or the body's.
  float dynamicFriction = 0.4f;    ///< Coefficient, combined with the cloth's or the body's.
  float rollingResistance = 0.0f;  ///< Lever arm, m, >= 0, added to a body's (RigidBodyDef).
};

/// A deforming collider owned by a PhysicsWorld.
struct DeformingCollider {
  std::shared_ptr<const DeformingShape> animation;  ///< Its clip.
  double timeOffset = 0.0;                          ///< From the definition.
  std::shared_ptr<const Shape> shape;               ///< Its shape now (end of the last step).
  std::vector<Sphere> spheres;                      ///< Its spheres now.
  std::vector<glm::vec3> centerVelocity;            ///< Per sphere over the last step, m/s.
  std::vector<float> radiusVelocity;                ///< Per sphere over the last step, m/s.
  float maxSurfaceSpeed = 0.0f;                     ///< Bound on every surface point's speed, m/s.
  float staticFriction = 0.6f;                      ///< From the definition.
  float dynamicFriction = 0.4f;                     ///< From the definition.
  float rollingResistance = 0.0f;                   ///< From the definition, m.
  /// Subtracted from its animation's sphere centres: how far the world's origin has moved
  /// (PhysicsWorld::shiftOrigin()) since the collider was created.
  glm::dvec3 animationShift{0.0};

  /// Velocity of the surface point @p point (normal @p normal) of primitive @p primitive of
  /// shape: the corner spheres' velocities blended by the weights of @p point projected onto the
  /// element's centre segment or triangle, each with its radius rate along the normal (exact for
  /// translation and uniform growth; first order in the element's rotation).
  glm::vec3 surfaceVelocity(uint32_t primitive, glm::vec3 point, glm::vec3 normal) const;
};

/// Counts from the last step.
struct WorldStats {
  uint32_t bodyPairs = 0;         ///< Broad-phase pairs tested.
  uint32_t rigidContacts = 0;     ///< Body contacts found (within the margin).
  uint32_t particleContacts = 0;  ///< Particle contacts found (within the margin).
  uint32_t awakeBodies = 0;       ///< Dynamic bodies awake after the step.
};

/// The simulation. Not copyable; single-threaded; all objects are owned and reached by handle.
class PhysicsWorld {
 public:
  /// Validates @p settings (throws spheremesh::Error naming the bad field).
  explicit PhysicsWorld(const PhysicsSettings& settings = {});
  /// Frees everything it owns.
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a body (see makeRigidBody() for the checks; throws spheremesh::Error). Mass properties
  /// are computed once per (shape, density, resolution) and shared.
  RigidBodyId createBody(const RigidBodyDef& def);
  /// Adds a cloth (see makeCloth(); throws spheremesh::Error).
  ClothId createCloth(const ClothDef& def);
  /// Adds a deforming collider at its pose for the current time (throws spheremesh::Error).
  ColliderId createDeformingCollider(const DeformingColliderDef& def);

  /// Advances by @p elapsed seconds of wall time in whole fixed steps (the rest is carried);
  /// returns the steps taken. Throws spheremesh::Error for NaN, infinite or negative time; a
  /// huge one is capped at maxStepsPerUpdate steps.
  int update(float elapsed);
  /// Takes one fixed step of settings().timeStep.
  void step();

  /// The body @p id (asserted valid).
  const RigidBody& body(RigidBodyId id) const { return bodies_[id.index]; }
  /// Sets the velocity of a dynamic or kinematic body and wakes it (throws for non-finite).
  void setBodyVelocity(RigidBodyId id, glm::vec3 linear, glm::vec3 angular);
  /// Teleports a body: shape origin to @p position, rotation @p orientation; wakes it.
  void setBodyTransform(RigidBodyId id, glm::vec3 position, glm::quat orientation);
  /// Moves the world's origin to @p newOrigin (given in the coordinates in use until now): every
  /// position becomes position - newOrigin, between steps, with velocities, orientations,
  /// contacts and sleep unchanged: bodies, cloth particles, deforming colliders (their
  /// animations are shifted as they play), the ground plane and the friction references kept
  /// for the next step. Far from the origin float positions step coarsely (6e-5 m 1 km out, so
  /// a body coasting there at 0.01 m/s does not move); a world that goes far should keep its
  /// origin near the action. Positions the caller keeps (kinematic or pinned-particle targets,
  /// later definitions, render poses) are the caller's to re-express; settings().groundHeight
  /// reads the shifted plane. Throws spheremesh::Error for a non-finite @p newOrigin.
  void shiftOrigin(glm::vec3 newOrigin);
  /// The cloth @p id.
  const Cloth& cloth(ClothId id) const { return cloths_[id.index]; }
  /// The cloth @p id, for pinning and moving particles between steps.
  Cloth& cloth(ClothId id) { return cloths_[id.index]; }
  /// The deforming collider @p id.
  const DeformingCollider& collider(ColliderId id) const { return colliders_[id.index]; }

  /// Bodies created.
  size_t bodyCount() const { return bodies_.size(); }
  /// Cloths created.
  size_t clothCount() const { return cloths_.size(); }
  /// Deforming colliders created.
  size_t colliderCount() const { return colliders_.size(); }
  /// Simulated time, s (steps times timeStep).
  double time() const { return double(steps_) * double(settings_.timeStep); }
  /// Steps taken.
  uint64_t stepCount() const { return steps_; }
  /// The settings in effect (ground normal normalised).
  const PhysicsSettings& settings() const { return settings_; }
  /// Counts from the last step.
  const WorldStats& stats() const { return stats_; }

  /// FNV-1a (64-bit) over the bytes of every body's pose and velocities, every particle's
  /// position and velocity and every collider's spheres, in creation order.
  uint64_t stateHash() const;
  /// Kinetic energy of dynamic bodies and free particles, J.
  double kineticEnergy() const;
  /// Gravitational potential energy -m g . x of dynamic bodies and free particles, J.
  double potentialEnergy() const;

 private:
  struct RigidContact;
  struct ContactGroup;
  struct ParticleContact;
  struct PlaneContact;
  struct ParticleHint;
  void updateColliders(float dt);
  void detectBodyContacts(float dt);
  void carryFrictionReferences();
  void detectParticleContacts(float dt);
  void integrateBodies(float h);
  void refreshInverseInertia();
  void solveBodyContacts(float h, float remaining);
  void solveParticleContacts(float h, float remaining);
  void updateBodyVelocities(float h);
  void solveBodyVelocities(float h);
  void updateSleep(float dt);

  PhysicsSettings settings_;
  FixedStep clock_;
  uint64_t steps_ = 0;
  std::vector<RigidBody> bodies_;
  std::vector<Cloth> cloths_;
  std::vector<DeformingCollider> colliders_;
  std::vector<RigidContact> bodyContacts_;
  // Static friction's reference of a contact touching at the end of the last step.
  struct CarriedReference {
    uint32_t a = 0, b = 0, feature = 0;
    glm::vec3 normal{0.0f}, refXA{0.0f}, refXB{0.0f};
    glm::quat refQA{1.0f, 0.0f, 0.0f, 0.0f}, refQB{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat rollQA{1.0f, 0.0f, 0.0f, 0.0f}, rollQB{1.0f, 0.0f, 0.0f, 0.0f};
    bool rolled = false;  // rollQA and rollQB hold rolling resistance's reference
  };
  std::vector<CarriedReference> carried_;  // sorted by (a, b, feature)
  std::vector<ContactGroup> contactGroups_;
  std::vector<ParticleContact> particleContacts_;
  std::vector<PlaneContact> planeContacts_;
  std::vector<std::vector<ParticleHint>> particleHints_;
  std::vector<std::vector<uint32_t>> bodyCandidates_, colliderCandidates_;
  std::vector<glm::mat3> inverseInertia_;  // per body, world frame, this substep
  std::vector<Contact> colliderContacts_;  // scratch: a body against a deforming collider's shape
  std::vector<glm::uvec4> inertiaKey_;  // per body, the orientation's bits (0: immovable) it is for
  std::map<std::tuple<const Shape*, float, int>,
           std::pair<std::shared_ptr<const Shape>, MassProperties>>
      massCache_;
  WorldStats stats_;
};

/// 64-bit FNV-1a of @p size bytes at @p data, continuing from @p hash.
uint64_t fnv1a(const void* data, size_t size, uint64_t hash = 14695981039346656037ull);

}  // namespace spheremesh
