#pragma once
/// @file rigid_body.h
/// Rigid bodies with sphere-mesh shapes: the definition a PhysicsWorld creates one from, the
/// state it integrates (XPBD rigid bodies, Müller, Macklin, Chentanez, Jeschke, Kim 2020,
/// "Detailed Rigid Body Simulation with Extended Position Based Dynamics") and the collision
/// spheres sampled from the shape that its narrow phase tests against other shapes' exact
/// signed distance (all of them where a shape has triangles; only the corner spheres between
/// shapes of spheres and cones, which also get the exact closest approach of each pair of
/// cones: see physics_world.h).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/mass_properties.h"
#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// How a body moves.
enum class RigidBodyType : uint8_t {
  Static,     ///< Never moves (scenery); infinite mass.
  Kinematic,  ///< Moves with the velocity the user sets; infinite mass, pushes others.
  Dynamic,    ///< Moved by gravity and contacts; finite mass from its solid and density.
};

/// Everything needed to create a body (Box2D-style value definition; defaults are usable).
struct RigidBodyDef {
  RigidBodyType type = RigidBodyType::Dynamic;    ///< Static, kinematic or dynamic.
  std::shared_ptr<const Shape> shape;             ///< Required; shared, never modified.
  glm::vec3 position{0.0f};                       ///< World position of the shape's origin, m.
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  ///< Shape to world rotation (normalised).
  glm::vec3 linearVelocity{0.0f};                 ///< Of the centre of mass, m/s.
  glm::vec3 angularVelocity{0.0f};                ///< World frame, rad/s.
  float density = 1000.0f;                        ///< kg/m^3, finite and > 0 for dynamic bodies.
  float staticFriction = 0.6f;                    ///< Coulomb static coefficient, >= 0.
  float dynamicFriction = 0.4f;                   ///< Coulomb kinetic coefficient, >= 0.
  float restitution = 0.0f;                       ///< Normal bounce in [0, 1].
  /// Rolling resistance as a lever arm, m, >= 0: a contact resists the bodies' relative turn
  /// about axes in its plane with a torque of at most the summed arms of both sides times its
  /// normal force (0: rolls freely, and a body that can rock on a rounded contact, a star on
  /// another's spoke, may rock for good; 0.5 mm lets piles of such bodies sleep, at about 15%
  /// more step time while they are awake).
  float rollingResistance = 0.0f;
  float linearDamping = 0.0f;    ///< 1/s.
  float angularDamping = 0.05f;  ///< 1/s.
  bool allowSleep = true;        ///< May fall asleep when at rest.
  /// Collision sample spacing as a fraction of each element's smallest corner radius: 0.5
  /// leaves valleys of at most 3% of that radius between neighbouring samples.
  float sampleSpacing = 0.5f;
  MassSettings massSettings;                     ///< Grid resolution of computeMassProperties().
  std::optional<MassProperties> massProperties;  ///< Given: used as is instead of computed.
  uint64_t userData = 0;                         ///< Passed through untouched.
};

/// A body owned by a PhysicsWorld. Poses are of the centre of mass; the shape's frame is the
/// body's frame shifted by localCenter (shape point s is at position + R (s - localCenter)).
struct RigidBody {
  RigidBodyType type = RigidBodyType::Dynamic;            ///< How it moves.
  std::shared_ptr<const Shape> shape;                     ///< Its geometry (shape frame).
  glm::vec3 position{0.0f};                               ///< Centre of mass, world, m.
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};          ///< Shape to world rotation.
  glm::vec3 linearVelocity{0.0f};                         ///< m/s.
  glm::vec3 angularVelocity{0.0f};                        ///< World frame, rad/s.
  glm::vec3 previousPosition{0.0f};                       ///< At the start of the substep.
  glm::quat previousOrientation{1.0f, 0.0f, 0.0f, 0.0f};  ///< At the start of the substep.
  glm::vec3 localCenter{0.0f};                            ///< Centre of mass in shape coordinates.
  float mass = 0.0f;                    ///< kg (0 for static and kinematic bodies).
  float inverseMass = 0.0f;             ///< 1/kg (0: immovable).
  glm::mat3 inertiaLocal{0.0f};         ///< About the centre of mass, shape axes, kg m^2.
  glm::mat3 inverseInertiaLocal{0.0f};  ///< Its inverse (0 when immovable).
  float staticFriction = 0.6f;          ///< From the definition.
  float dynamicFriction = 0.4f;         ///< From the definition.
  float restitution = 0.0f;             ///< From the definition.
  float rollingResistance = 0.0f;       ///< From the definition, m.
  float linearDamping = 0.0f;           ///< 1/s.
  float angularDamping = 0.0f;          ///< 1/s.
  bool allowSleep = true;               ///< From the definition.
  bool awake = true;                    ///< False while asleep (dynamic bodies only).
  float sleepTime = 0.0f;               ///< Seconds it has been slow enough to sleep.
  uint64_t userData = 0;                ///< From the definition.
  /// Collision spheres relative to the centre of mass, body axes: first every sphere of the
  /// sphere-mesh (cornerCount of them; they hold every extreme point, so they are exact against
  /// a plane), then interpolated spheres sampled along segments and over triangles.
  std::vector<Sphere> samples;
  uint32_t cornerCount = 0;  ///< Leading entries of samples that are mesh spheres.
  /// Spheres bounding each run of kSampleGroup consecutive samples (same frame as samples), so
  /// a narrow phase can reject a whole run with one test.
  std::vector<Sphere> sampleGroups;
  static constexpr uint32_t kSampleGroup = 8;  ///< Samples per entry of sampleGroups.
  /// Shapes with at most this many primitives get samplePrimitives and groupPrimitives.
  static constexpr uint32_t kMaskedPrimitives = 8;
  /// Per sample, bit p set when the sample's sphere lies inside the bounding sphere of primitive
  /// p: a sample can touch only what one of those can reach, so a narrow phase that knows which
  /// primitives can reach the other body skips the rest (empty for larger shapes).
  std::vector<uint8_t> samplePrimitives;
  /// Per entry of sampleGroups, the union of its samples' samplePrimitives (empty likewise).
  std::vector<uint8_t> groupPrimitives;
  glm::vec3 boxCenter{0.0f};      ///< Shape bounds centre relative to the centre of mass.
  glm::vec3 boxHalfExtent{0.0f};  ///< Half extent of the shape bounds (body axes).
  float boundingRadius = 0.0f;    ///< Radius about the centre of mass holding the solid.
  /// Solver bookkeeping: a bound on how far any point of the solid has moved since the world
  /// last detected contacts (lets speculative contacts that cannot have closed be skipped).
  float sweptDistance = 0.0f;
  float sweptAngle = 0.0f;  ///< Solver bookkeeping: a bound on its turn since then, rad.
  /// Solver bookkeeping: how far the centre moved in this substep, summed from its moves (its
  /// velocity is this over the substep; position - previousPosition loses a small move's digits
  /// far from the origin).
  glm::vec3 substepMove{0.0f};

  /// True when contacts and gravity move it now (dynamic and awake).
  bool movable() const { return inverseMass > 0.0f && awake; }
  /// World position of body-local point @p r (relative to the centre of mass).
  glm::vec3 toWorld(glm::vec3 r) const { return position + orientation * r; }
  /// World position of shape point @p s.
  glm::vec3 shapeToWorld(glm::vec3 s) const { return toWorld(s - localCenter); }
  /// Shape coordinates of world point @p p.
  glm::vec3 worldToShape(glm::vec3 p) const;
  /// World inverse inertia R I^-1 R^T (0 when immovable or asleep).
  glm::mat3 inverseInertiaWorld() const;
  /// World-space box of the solid.
  Aabb worldBounds() const;
};

/// Builds a body from @p def: validates it (throws spheremesh::Error naming the field: no
/// shape, non-finite pose or velocity, a dynamic body with density <= 0 or zero volume,
/// friction, damping or rolling resistance < 0 or not finite, restitution outside [0, 1]), computes
/// the mass properties for dynamic bodies and samples the collision spheres.
RigidBody makeRigidBody(const RigidBodyDef& def);

/// Collision spheres of @p mesh (see RigidBody::samples), in shape coordinates: every sphere,
/// then for each segment and each triangle edge (each edge once) interior samples, then each
/// triangle's interior barycentric grid, with spacing @p spacing times the element's smallest
/// corner radius, at most 8 intervals per edge. @p cornerCount receives the number of spheres.
std::vector<Sphere> collisionSamples(const SphereMesh& mesh, float spacing, uint32_t* cornerCount);

}  // namespace spheremesh
