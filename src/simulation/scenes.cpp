// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/simulation/scenes.h"

#include <cmath>

#include "scanfeat/math.h"

namespace scanfeat {
namespace sim {

namespace {
Polyline chain(std::initializer_list<std::pair<double, double>> pts, bool closed = false) {
  Polyline p;
  p.closed = closed;
  for (const auto& [x, y] : pts) p.points.emplace_back(x, y);
  return p;
}
// n poses on an ellipse, heading along the (counter-clockwise) motion.
void ellipseTrajectory(Scene& s, double cx, double cy, double a, double b, int n) {
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    s.trajectory.push_back({cx + a * std::cos(t), cy + b * std::sin(t),
                            std::atan2(b * std::cos(t), -a * std::sin(t))});
  }
}
// n poses along x from 0 to `length`, swaying sideways as amplitude sin(wavenumber x), heading
// along the motion.
void swayTrajectory(Scene& s, double length, double amplitude, double wavenumber, int n) {
  const double slope = amplitude * wavenumber;
  for (int k = 0; k < n; ++k) {
    Pose2 p;
    p.x = length * k / (n - 1.0);
    p.y = amplitude * std::sin(wavenumber * p.x);
    p.theta = std::atan(slope * std::cos(wavenumber * p.x));
    s.trajectory.push_back(p);
  }
}
}  // namespace

Scene laboratoryScene() {
  Scene s;
  s.name = "laboratory";
  // Outer walls (10 x 7 m) with an alcove in the south wall and a doorway in the east wall
  // that opens onto a hallway.
  s.polylines.push_back(chain({{10, 4},
                               {10, 7},
                               {0, 7},
                               {0, 0},
                               {4, 0},
                               {4, -0.8},
                               {5.5, -0.8},
                               {5.5, 0},
                               {10, 0},
                               {10, 3}}));
  s.polylines.push_back(chain({{12.5, 0.5}, {12.5, 6.5}}));  // hallway wall behind the door
  // Cabinets against the walls (three faces each), desks and a rotated box.
  s.polylines.push_back(chain({{0, 4.5}, {0.6, 4.5}, {0.6, 6.0}, {0, 6.0}}));
  s.polylines.push_back(chain({{7, 0}, {7, 0.5}, {8.5, 0.5}, {8.5, 0}}));
  s.polylines.push_back(chain({{9.5, 5.0}, {9.5, 6.4}, {10, 6.4}}));
  s.addBox(3.5, 5.4, 1.6, 0.8);
  s.addBox(7.2, 5.3, 0.8, 0.8, deg2rad(30));
  s.addBox(2.2, 1.2, 0.6, 0.9, deg2rad(-20));
  // Pillars and bins.
  s.circles.push_back({{5.0, 1.8}, 0.25});
  s.circles.push_back({{8.7, 2.3}, 0.15});
  s.circles.push_back({{1.6, 3.4}, 0.2});
  s.circles.push_back({{5.6, 5.4}, 0.3});
  // 50 poses on an elliptic loop through the room, heading along the motion.
  ellipseTrajectory(s, 5.0, 3.5, 2.8, 0.8, 50);
  return s;
}

Scene corridorScene() {
  Scene s;
  s.name = "corridor";
  // South wall with door recesses (1.0 m wide, 0.4 m deep), the end wall, and the north wall
  // with recesses and one open door into a room.
  Polyline south;
  south.points.emplace_back(0, 0);
  for (double a : {3.0, 9.0, 15.0, 21.0}) {
    south.points.emplace_back(a, 0);
    south.points.emplace_back(a, -0.4);
    south.points.emplace_back(a + 1, -0.4);
    south.points.emplace_back(a + 1, 0);
  }
  south.points.emplace_back(28, 0);
  south.points.emplace_back(28, 2.4);
  for (double a : {24.0, 18.0}) {
    south.points.emplace_back(a + 1, 2.4);
    south.points.emplace_back(a + 1, 2.8);
    south.points.emplace_back(a, 2.8);
    south.points.emplace_back(a, 2.4);
  }
  south.points.emplace_back(14, 2.4);  // open door between x = 13 and 14
  s.polylines.push_back(south);
  Polyline north;
  north.points.emplace_back(13, 2.4);
  for (double a : {6.0}) {
    north.points.emplace_back(a + 1, 2.4);
    north.points.emplace_back(a + 1, 2.8);
    north.points.emplace_back(a, 2.8);
    north.points.emplace_back(a, 2.4);
  }
  north.points.emplace_back(0, 2.4);
  north.points.emplace_back(0, 0);
  s.polylines.push_back(north);
  // The room behind the open door.
  s.polylines.push_back(chain({{11.0, 2.4}, {11.0, 5.2}, {16.0, 5.2}, {16.0, 2.4}}));
  // A column against the south wall, a bin and a pillar.
  s.circles.push_back({{7.5, 0.25}, 0.2});
  s.circles.push_back({{19.5, 1.95}, 0.15});
  s.circles.push_back({{26.3, 1.0}, 0.25});
  for (int k = 0; k < 50; ++k) {
    Pose2 p;
    p.x = 0.8 + 23.5 * k / 49.0;
    p.y = 1.2 + 0.25 * std::sin(0.5 * p.x);
    p.theta = std::atan(0.125 * std::cos(0.5 * p.x));
    s.trajectory.push_back(p);
  }
  return s;
}

Scene hallScene() {
  Scene s;
  s.name = "hall";
  s.polylines.push_back(chain({{0, 0}, {14, 0}, {14, 9}, {0, 9}}, true));
  s.addBox(4.0, 6.5, 1.2, 0.8);
  s.circles.push_back({{7.0, 4.5}, 0.3});
  s.circles.push_back({{10.5, 2.0}, 0.2});
  s.addPerson(3.0, 2.0, 0.4);
  s.addPerson(5.5, 3.0, 2.0);
  s.addPerson(9.0, 6.5, -1.0);
  s.addPerson(11.5, 4.8, 1.2);
  s.addPerson(12.0, 7.5, 3.0);
  s.addPerson(6.5, 7.8, -0.3);
  ellipseTrajectory(s, 7.0, 4.5, 4.5, 2.0, 50);
  return s;
}

Scene streetScene() {
  Scene s;
  s.name = "street";
  s.max_range = 30.0;
  // Building fronts 9 m either side of the road, one with an alley and a recessed entrance.
  s.polylines.push_back(chain({{-10, -9}, {18, -9}, {18, -14}}));
  s.polylines.push_back(
      chain({{22, -14}, {22, -9}, {35, -9}, {35, -10.5}, {38, -10.5}, {38, -9}, {70, -9}}));
  s.polylines.push_back(chain({{-10, 9}, {70, 9}}));
  // Parked cars (4.5 x 1.8 m) along both kerbs, trees on the pavements, pedestrians.
  for (double x : {2.0, 8.0, 14.5, 27.0, 33.0, 46.0}) s.addBox(x, -5.0, 4.5, 1.8);
  for (double x : {5.0, 11.0, 24.0, 30.5, 41.0}) s.addBox(x, 5.0, 4.5, 1.8, deg2rad(2));
  for (double x : {0.0, 10.0, 20.0, 30.0, 40.0, 50.0}) {
    s.circles.push_back({{x + 3.0, -7.0}, 0.25});
    s.circles.push_back({{x + 7.5, 7.0}, 0.3});
  }
  s.addPerson(6.0, -7.8, 0.0);
  s.addPerson(17.0, 7.6, 3.1);
  s.addPerson(25.5, -7.5, 1.5);
  s.addPerson(36.5, 7.8, -1.0);
  s.addPerson(44.0, -7.9, 0.3);
  swayTrajectory(s, 40.0, 0.5, 0.2, 50);
  return s;
}

Scene longCorridorScene() {
  Scene s;
  s.name = "long-corridor";
  s.max_range = 30.0;
  // Two straight walls 2.6 m either side of the centre line, 48 m long, closed at both ends:
  // from the centre line a wall is seen at 31 deg incidence 5 m ahead, 20 deg at 7.6 m and 5 deg
  // at 30 m, where readings 0.5 deg apart lie 6 m apart along it.
  s.polylines.push_back(chain({{-3.0, -2.6}, {45.0, -2.6}, {45.0, 2.6}, {-3.0, 2.6}}, true));
  swayTrajectory(s, 15.0, 0.6, 0.7, 50);
  return s;
}

Scene wallScene() {
  Scene s;
  s.name = "wall";
  s.polylines.push_back(chain({{2.0, -1.5}, {2.6, 2.0}}));
  s.trajectory.push_back({});
  return s;
}

Scene circleScene() {
  Scene s;
  s.name = "circle";
  s.circles.push_back({{2.5, 0.4}, 0.3});
  s.trajectory.push_back({});
  return s;
}

Scene cornerScene() {
  Scene s;
  s.name = "corner";
  s.polylines.push_back(chain({{3.0, -2.0}, {3.0, 1.0}, {0.5, 2.5}}));
  s.trajectory.push_back({});
  return s;
}

Scene virtualCornerScene() {
  Scene s;
  s.name = "virtual-corner";
  s.polylines.push_back(chain({{3.0, -2.0}, {3.0, 0.3}}));
  s.polylines.push_back(chain({{2.6, 1.0}, {0.5, 2.4}}));
  s.trajectory.push_back({});
  return s;
}

namespace {
// A wall from a to b (axis-parallel) with door recesses of 1 m width and 0.4 m depth starting at
// the given distances from a, dug on the side `into` points to.
void wallWithRecesses(Polyline& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& into, std::initializer_list<double> at) {
  const Eigen::Vector2d u = (b - a).normalized();
  p.points.push_back(a);
  for (double t : at) {
    p.points.push_back(a + t * u);
    p.points.push_back(a + t * u + 0.4 * into);
    p.points.push_back(a + (t + 1.0) * u + 0.4 * into);
    p.points.push_back(a + (t + 1.0) * u);
  }
}
// A closed, axis-parallel rectangle given counter-clockwise from its lower-left corner, with
// recesses on each side (distances along the side), dug outwards (`outwards` true) or inwards.
Polyline recessedBox(double x0, double y0, double x1, double y1, bool outwards,
                     std::initializer_list<double> south, std::initializer_list<double> east,
                     std::initializer_list<double> north, std::initializer_list<double> west) {
  Polyline p;
  p.closed = true;
  const double s = outwards ? 1.0 : -1.0;
  wallWithRecesses(p, {x0, y0}, {x1, y0}, {0, -s}, south);
  wallWithRecesses(p, {x1, y0}, {x1, y1}, {s, 0}, east);
  wallWithRecesses(p, {x1, y1}, {x0, y1}, {0, s}, north);
  wallWithRecesses(p, {x0, y1}, {x0, y0}, {-s, 0}, west);
  return p;
}
}  // namespace

Scene floorScene() {
  Scene s;
  s.name = "floor";
  // A 30 x 20 m floor: a ring corridor 2.5 m wide around two blocks of rooms, and a cross
  // corridor between the blocks; door recesses on every corridor, columns and cabinets.
  s.polylines.push_back(
      recessedBox(0, 0, 30, 20, true, {4, 10.5, 18, 24}, {5, 12}, {6, 14, 21}, {4.5, 13}));
  s.polylines.push_back(recessedBox(2.5, 2.5, 13.75, 17.5, false, {5}, {3, 10}, {4}, {8}));
  s.polylines.push_back(recessedBox(16.25, 2.5, 27.5, 17.5, false, {3.5}, {6}, {2, 7}, {4.5, 11}));
  s.addBox(23.0, 19.6, 1.6, 0.6);  // cabinets against the outer walls
  s.addBox(29.6, 15.0, 0.6, 1.2);
  s.addBox(7.0, 0.35, 1.4, 0.5);
  s.circles.push_back({{0.35, 9.0}, 0.2});  // columns
  s.circles.push_back({{14.2, 6.0}, 0.15});
  s.circles.push_back({{15.8, 13.0}, 0.15});
  s.circles.push_back({{20.0, 2.05}, 0.2});
  s.circles.push_back({{10.0, 19.6}, 0.25});
  s.circles.push_back({{29.6, 8.0}, 0.2});
  // Around the ring, through the cross corridor, and back along the east and south corridors:
  // every corridor at least once and half of them twice, 0.3 m between scans.
  const std::vector<Eigen::Vector2d> way = {
      {8, 1.25},  {28.75, 1.25}, {28.75, 18.75}, {1.25, 18.75}, {1.25, 1.25},
      {15, 1.25}, {15, 18.75},   {28.75, 18.75}, {28.75, 1.25}, {8, 1.25}};
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    const double len = (way[k + 1] - way[k]).norm();
    const int n = static_cast<int>(std::round(len / 0.3));
    for (int i = 0; i < n; ++i) pts.push_back(way[k] + (way[k + 1] - way[k]) * (double(i) / n));
  }
  // Heading along the path, smoothed over 1.2 m so that corners are turned, not jumped.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d d = pts[std::min(k + 2, pts.size() - 1)] - pts[k >= 2 ? k - 2 : 0];
    s.trajectory.push_back({pts[k].x(), pts[k].y(), std::atan2(d.y(), d.x())});
  }
  return s;
}

std::vector<std::string> sceneNames() {
  return {"laboratory", "corridor", "hall",   "street",         "long-corridor",
          "wall",       "circle",   "corner", "virtual-corner", "floor"};
}

bool sceneByName(const std::string& name, Scene& out) {
  if (name == "laboratory" || name == "lab")
    out = laboratoryScene();
  else if (name == "corridor")
    out = corridorScene();
  else if (name == "hall")
    out = hallScene();
  else if (name == "street")
    out = streetScene();
  else if (name == "long-corridor")
    out = longCorridorScene();
  else if (name == "wall")
    out = wallScene();
  else if (name == "circle")
    out = circleScene();
  else if (name == "corner")
    out = cornerScene();
  else if (name == "virtual-corner")
    out = virtualCornerScene();
  else if (name == "floor")
    out = floorScene();
  else
    return false;
  return true;
}

}  // namespace sim
}  // namespace scanfeat
