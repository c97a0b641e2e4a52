// The paper's identification and spotting: image objects become labelled percepts
// with azimuth, elevation and a rough distance.
//
// Reads:  ImageObjects per colour, largest first (objects.hpp); the calibration; the beacon
//         table of the field file; the camera geometry of the frame.
// Writes: ObjectPercepts in this order: ball, beacons, goals, red players, blue players,
//         field edges.
// Rules:
//   ball    the largest orange object (at most one).
//   beacon  a pink object and a yellow, blue or green object, one directly above the other:
//           horizontal overlap >= min_overlap x the narrower width, at most max_gap_px empty
//           rows between them (or overlapping by at most half the shorter height), areas
//           within max_area_ratio. The colour on top and the one below name the beacon in
//           the BeaconTable; pairs that name no beacon are not beacons. The best pairs
//           (fewest rows apart) are taken first; each object and each beacon id once.
//           Only the kBeaconCandidates largest objects of each colour are considered.
//   goal    the largest yellow (blue) object not part of a beacon (at most one per colour)
//           that stands on the carpet: the ray through its lower boundary (y1 + 0.5, at its
//           centre column) must point down by at least half the angle at which the carpet
//           is seen at the goal's table distance d (atan(height / d)), less a slack of
//           kGoalBottomSlack for tilt errors. A lone beacon band (its pink partner hidden
//           or outside the image) floats at or above the camera's height and fails this.
//   player  every red or dark-blue object (kMaxPlayerObjects per team, largest first).
//   edge    every white object (kMaxEdgeObjects, largest first).
// Spotting (pinhole, square pixels, focal length f = (width / 2) / tan(fov / 2)):
//   azimuth   = atan((cx0 - x) / f), x the centre of gravity, cx0 = (width - 1) / 2: the
//               image's left edge (x = -0.5) is at +fov / 2;
//   elevation = atan((cy0 - y) / f) likewise, positive up;
//   distance  ball: ball_area(ball_size_feature(area, bbox)), and for a ball clear of the image
//             border whose centre's ray goes down steeply, where that ray meets the plane of
//             the ball's centre (ball_radius above the carpet): weighted from 0 at a
//             depression of kBallGroundFrom to 1 at kBallGroundFull. Near the feet the size
//             reads short (the table's power law is of the horizontal distance, the picture's
//             size of the slant one); the ray's error there is the tilt's, a few mm;
//             beacon: beacon_area(area of both bands); goal:
//             goal_height(bbox height); players: not estimated (-1) but too_close when the
//             area exceeds too_close_area_px; edge: where the ray through the lower
//             boundary of the object's lowest row (y1 + 0.5) at its centre column meets the
//             carpet, from camera height and tilt (-1 if at or above the horizon).
//   Table features and the too-close area are rescaled to the calibration's reference width.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "services/robot/vision/calibration.hpp"
#include "services/robot/vision/objects.hpp"

namespace qs::model {
struct FieldModel;
}

namespace qs::vision {

// Where the camera is for this frame.
struct CameraGeometry {
  double horizontal_fov = 52.0 * std::numbers::pi / 180.0;  // rad
  double height = 0.17;                                     // m, optical centre above the carpet
  double tilt = 0.0;          // rad, optical axis above the horizontal (negative looks down)
  double ball_radius = 0.04;  // m: the ball's centre lies this high above the carpet
};

// The pinhole model of an image of width x height px.
struct Pinhole {
  double f = 1;   // px, focal length
  double cx = 0;  // px, principal point (the image centre, pixel coordinates)
  double cy = 0;  // px

  static Pinhole of(int width, int height, double horizontal_fov);
  double azimuth(double x) const;    // rad, positive left of the axis
  double elevation(double y) const;  // rad, positive above the axis
  // rad, elevation above the horizontal of the ray through (x, y) of a camera whose
  // optical axis is `tilt` above the horizontal (no roll).
  double ray_elevation(double x, double y, double tilt) const;
  // m, horizontal distance from the camera to where the ray through (x, y) meets the
  // carpet; negative if the ray does not go down.
  double ground_distance(double x, double y, double height, double tilt) const;
};

// A beacon as the vision sees it: which band is on top.
struct BeaconSignature {
  int id = 0;        // 1..6 as in the field file
  std::string name;  // e.g. "pink-yellow"
  Colour top = Colour::kPink;
  Colour bottom = Colour::kYellow;
};
using BeaconTable = std::vector<BeaconSignature>;

// The beacons of deploy/fields/default.yaml.
BeaconTable default_beacon_table();
// The beacons of a loaded field; throws config::ConfigError for a band colour the vision
// has no template for.
BeaconTable beacon_table_from(const model::FieldModel& field);

// Mirrors qs_msg_ObjectLabel (idl/perception.idl), same order (checked at the robot
// app's edge, services/robot/app/robot_msg.hpp).
enum class ObjectLabel : uint8_t {
  kBall,
  kBeacon,
  kGoalYellow,
  kGoalBlue,
  kPlayerRed,
  kPlayerBlue,
  kEdge
};
// "ball", "beacon", "goal-yellow", "goal-blue", "player-red", "player-blue", "edge".
const char* label_name(ObjectLabel l);

// One identified and spotted object; mirrors qs_msg_VisionObject plus the centre of gravity
// and the colour bits (so a renderer's ground truth can be matched against it).
struct ObjectPercept {
  ObjectLabel label = ObjectLabel::kBall;
  int beacon_id = 0;       // 1..6 if a beacon, else 0
  float azimuth = 0;       // rad, centre of gravity relative to the camera axis, positive left
  float elevation = 0;     // rad, positive up
  float distance = -1;     // m, rough; negative if not estimated
  uint32_t area = 0;       // px
  BoundingBox bbox;        // px, inclusive
  bool too_close = false;  // players only: the collision alert
  float cx = 0;            // px, centre of gravity
  float cy = 0;            // px
  uint8_t colours = 0;     // class bits of the parts (two for a beacon)
};

// "ball", "beacon-<name>" (or "beacon-<id>" if the id is not in `beacons`), "goal-yellow",
// "goal-blue", "player-red", "player-blue", "edge".
std::string percept_name(const ObjectPercept& p, const BeaconTable& beacons);

constexpr size_t kMaxPercepts = 64;      // as VisionReport.objects
constexpr size_t kBeaconCandidates = 8;  // per colour
constexpr size_t kMaxPlayerObjects = 8;  // per team
constexpr size_t kMaxEdgeObjects = 4;
// px: what the ball_area table reads: the ball's area, or the area of the disc whose
// diameter is its box's larger side if that is larger. A ball cut by the image border or
// partly hidden by a leg keeps its full extent in one direction, and a highlight or shadow
// that is not classified makes holes in the area but not in the box.
double ball_size_feature(uint32_t area, const BoundingBox& box);
// rad (1 degree): slack of the goal's stands-on-the-carpet test (camera tilt errors)
constexpr double kGoalBottomSlack = std::numbers::pi / 180;
// the ball's distance from its ray (see above): depressions in rad
constexpr double kBallGroundFrom = 10 * std::numbers::pi / 180;
constexpr double kBallGroundFull = 25 * std::numbers::pi / 180;
// rad: the highest elevation the lower boundary of a goal at table distance d may have.
double goal_bottom_limit(double camera_height, double d);

// Objects of each colour, indexed by colour_index(), each largest first.
using ObjectsByColour = std::array<std::span<const ImageObject>, kColours>;

// Appends the percepts of one frame (width x height px) to `out`; allocates nothing if
// `out` has room for kMaxPercepts more.
void identify(const ObjectsByColour& objects, int width, int height,
              const VisionCalibration& calibration, const BeaconTable& beacons,
              const CameraGeometry& camera, std::vector<ObjectPercept>& out);

}  // namespace qs::vision
