// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scenes.h
/// The built-in evaluation scenes, each with a 50-pose trajectory (the SLAM floor: 550).
#include <string>
#include <vector>

#include "scanfeat/simulation/scene.h"

namespace scanfeat {
namespace sim {

/// Furnished laboratory: walls with an alcove and a doorway, cabinets, desks, a rotated box,
/// pillars and bins.
Scene laboratoryScene();
/// Corridor with door recesses on both sides, open doors into rooms, a column and bins.
Scene corridorScene();
/// Hall for the segmentation study: walls, pillars and six standing people (legs).
Scene hallScene();
/// Street for the segmentation study (30 m range): building fronts with a gap, parked cars,
/// trees and pedestrians along a 40 m drive.
Scene streetScene();
/// A long straight corridor (30 m range) for walls seen at grazing incidence: two walls 2.6 m
/// from the centre line, seen from 5 to 30 m ahead at 31 to 5 deg, along a 15 m drive.
Scene longCorridorScene();
/// A single wall, circle, real corner or virtual corner seen from a fixed pose (Monte Carlo).
Scene wallScene();
Scene circleScene();
Scene cornerScene();
Scene virtualCornerScene();

/// A building floor for SLAM: a ring corridor around two blocks of rooms and a cross corridor,
/// with door recesses, columns and cabinets; a 550-pose trajectory that drives every corridor
/// and revisits half of them (loops long enough for odometry to drift).
Scene floorScene();
/// Names accepted by sceneByName: laboratory, corridor, hall, street, long-corridor, wall,
/// circle, corner, virtual-corner, floor.
std::vector<std::string> sceneNames();
bool sceneByName(const std::string& name, Scene& out);

}  // namespace sim
}  // namespace scanfeat
