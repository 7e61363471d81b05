#pragma once
/// Seeded random environments: forests (Sec. 4.6, Table 4.3; Sec. 6.4.1.4) and mazes with choke
/// regions (Sec. 4.6.2 Table 4.2, Table 4.3; Sec. 7.3.1). Same config and seed give the same map
/// bit for bit (only the raw std::mt19937_64 sequence is used, never std distributions).

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "map/obstacle_map.hpp"

namespace mrnav::map {

/// A ball that must stay free of obstacles, e.g. around a robot's start or goal position.
struct KeepOutRegion {
  /// Centre [m], world frame.
  Vector3 center{Vector3::Zero()};
  /// No obstacle box may come closer than this to `center` [m], >= 0.
  double radius{1.0};

  template <class V>
  void visitFields(V& v) {
    v("center", center, "centre [m], world frame");
    v("radius", radius, "clearance radius [m], >= 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Fields every generator shares: the workspace it fills, the octree leaf size, the existence
/// probability of its voxels and the balls it must leave free. Generator configs derive from it
/// and list these fields first.
struct GeneratorCommon {
  /// Workspace minimum corner [m] (Sec. 4.6).
  Vector3 workspace_min{-25.0, -25.0, 0.0};
  /// Workspace maximum corner [m], > workspace_min per axis.
  Vector3 workspace_max{25.0, 25.0, 5.0};
  /// Octree leaf size [m], > 0 (Sec. 4.6, 6.4.1.4: 0.5 m).
  double resolution{0.5};
  /// Existence probability of every generated voxel, in (0.5, 1].
  double existence_probability{1.0};
  /// Balls no obstacle may touch (robot starts and goals).
  std::vector<KeepOutRegion> keep_out;

  template <class V>
  void visitCommonFields(V& v) {
    v("workspace_min", workspace_min, "workspace minimum corner [m]");
    v("workspace_max", workspace_max, "workspace maximum corner [m], > workspace_min");
    v("resolution", resolution, "octree leaf size [m], > 0");
    v("existence_probability", existence_probability, "probability of obstacle voxels, (0.5, 1]");
    v("keep_out", keep_out, "balls no obstacle may touch (robot starts and goals)");
  }
  /// Workspace, resolution and probability checks (keep_out balls validate themselves).
  void validateCommon(core::Violations& out, const std::string& path) const;
};

/// Random forest of vertical cylinders (Sec. 4.6: radius-15 m forest, trees of radius 0.5 m,
/// 10 % occupancy at 0.5 m resolution in a 50 x 50 x 5 m workspace; Sec. 6.4.1.4: 6 m trees,
/// density rho = ratio of occupied octree cells within the forest).
///
/// The forest region is every leaf voxel whose centre lies in the workspace, within
/// `forest_radius` of `forest_center` horizontally (anywhere in the workspace footprint when
/// `forest_radius` is 0), and at most `tree_height` above the workspace floor. Trees stand on
/// the floor; a tree occupies the voxel columns of the forest region whose centres lie within
/// `tree_radius` of its axis (at least the column containing the axis), for the region's full
/// height. Because trees fill whole columns, rho is also the covered fraction of the forest's
/// ground area.
/// A tree that would touch a keep-out ball is not planted.
struct ForestConfig : GeneratorCommon {
  /// Horizontal centre of the forest disc [m]; z is ignored.
  Vector3 forest_center{Vector3::Zero()};
  /// Forest disc radius [m], >= 0; 0 = the whole workspace footprint (Table 4.3: 15 m).
  double forest_radius{15.0};
  /// rho: fraction of forest-region voxels occupied, in [0, 1) (Sec. 4.6: 0.1).
  double density{0.1};
  /// Tree (cylinder) radius [m], > 0 (Table 4.3, Sec. 6.4.1.4: 0.5 m).
  double tree_radius{0.5};
  /// Tree height above the workspace floor [m], > 0; clipped to the workspace (Sec. 6.4.1.4: 6 m).
  double tree_height{6.0};

  template <class V>
  void visitFields(V& v) {
    visitCommonFields(v);
    v("forest_center", forest_center, "horizontal centre of the forest disc [m]; z ignored");
    v("forest_radius", forest_radius, "forest disc radius [m], >= 0; 0 = whole workspace");
    v("density", density, "rho: occupied fraction of forest voxels, in [0, 1)");
    v("tree_radius", tree_radius, "tree cylinder radius [m], > 0");
    v("tree_height", tree_height, "tree height above the floor [m], > 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Random 2.5D maze with choke regions (Table 4.2, 4.3: "maze-like environment with choke
/// regions"; Sec. 7.3.1: concave regions where robots may deadlock).
///
/// A square grid of `cell_count` x `cell_count` cells of pitch `cell_size`, centred on
/// `maze_center`, is walled on every grid line (walls `wall_thickness` thick, `wall_height`
/// high from the workspace floor). A random spanning tree of the cells, grown by randomised
/// depth-first search (long corridors and dead ends, i.e. concave regions), decides which inner
/// walls get a door; every other inner wall also gets one with `extra_opening_probability`
/// (loops). Each side of the outer wall gets `entrances_per_side` doors at random cells. A door
/// is a gap `door_width` wide at a random position along its wall; doors narrower than the
/// corridor (`cell_size - wall_thickness`) are the choke regions. Lengths are in whole voxels,
/// so `cell_size`, `wall_thickness` and `door_width` must be multiples of `resolution`. Wall
/// voxels inside a keep-out ball are left out.
struct MazeConfig : GeneratorCommon {
  /// Horizontal centre of the maze [m]; z is ignored.
  Vector3 maze_center{Vector3::Zero()};
  /// Cells per side, >= 1.
  int cell_count{10};
  /// Grid pitch [m], a multiple of resolution, > wall_thickness.
  double cell_size{3.0};
  /// Wall thickness [m], a positive multiple of resolution.
  double wall_thickness{0.5};
  /// Wall height above the workspace floor [m], > 0; clipped to the workspace.
  double wall_height{5.0};
  /// Door (choke) width [m], a positive multiple of resolution, <= cell_size - wall_thickness.
  double door_width{1.0};
  /// Probability that an inner wall off the spanning tree also gets a door, in [0, 1].
  double extra_opening_probability{0.15};
  /// Doors in each side of the outer wall, in [0, cell_count].
  int entrances_per_side{2};
  /// Probability that a wall segment (one cell side, between the corner posts) is low, in
  /// [0, 1]: a 3D maze whose routes can climb over low walls (Sec. 4.6.3.3 uses "3D maze like
  /// environments"; docs/map.md "3D mazes"). Drawn from a stream of its own, so the same seed
  /// gives the same corridors and doors whatever this value.
  double low_wall_probability{0.0};
  /// Height of a low wall above the workspace floor [m], in (0, wall_height) when
  /// low_wall_probability > 0.
  double low_wall_height{3.5};

  template <class V>
  void visitFields(V& v) {
    visitCommonFields(v);
    v("maze_center", maze_center, "horizontal centre of the maze [m]; z ignored");
    v("cell_count", cell_count, "cells per side, >= 1");
    v("cell_size", cell_size, "grid pitch [m], multiple of resolution, > wall_thickness");
    v("wall_thickness", wall_thickness, "wall thickness [m], positive multiple of resolution");
    v("wall_height", wall_height, "wall height above the floor [m], > 0");
    v("door_width", door_width, "door width [m], multiple of resolution, <= corridor width");
    v("extra_opening_probability", extra_opening_probability,
      "probability of a door in an inner wall off the spanning tree, [0, 1]");
    v("entrances_per_side", entrances_per_side,
      "doors per side of the outer wall, [0, cell_count]");
    v("low_wall_probability", low_wall_probability,
      "probability that a wall segment is low (3D maze), [0, 1]");
    v("low_wall_height", low_wall_height, "height of a low wall [m], in (0, wall_height)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Generates a forest (see ForestConfig): trees are planted at uniformly random axis positions
/// in the forest region until the occupied fraction is closest to rho. Throws core::ConfigError
/// for an invalid config, std::invalid_argument when the forest region holds no voxel, and
/// std::runtime_error when keep-out regions leave too little room to reach the density.
[[nodiscard]] ObstacleMap generateForest(const ForestConfig& config, std::uint64_t seed);

/// Generates a maze (see MazeConfig). Throws core::ConfigError for an invalid config.
[[nodiscard]] ObstacleMap generateMaze(const MazeConfig& config, std::uint64_t seed);

/// Occupied fraction of the forest region of `config` in `map` (the measured rho); throws
/// std::invalid_argument when the resolutions differ or the region holds no voxel.
[[nodiscard]] double forestDensity(const ObstacleMap& map, const ForestConfig& config);

}  // namespace mrnav::map
