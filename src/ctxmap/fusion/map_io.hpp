#pragma once
// The fusion stage's files in the run directory, each written atomically.
//
// semantic_map.ply (format_version 1): ASCII PLY, one vertex per GM point with
//   double x, y, z (z = 0) [m, map frame]; int class_id, instance_id (0: no object);
//   uchar movability_id (0 unknown, 1 immovable, 2 movable, 3 mobile); uchar red, green, blue
//   (the class colour, fusion::class_color). The header's comments carry
//   "ctxmap semantic map format_version 1", one "comment class <id> <name>" per class
//   (id 0 = unlabeled, then the classes sorted by name; names may contain spaces), and
//   "comment movability <id> <name>" for the four movability ids.
// semantic_map.csv: header x,y,class,instance,movability; class quoted when it holds a comma or
//   quote; movability by name (unknown, immovable, movable, mobile).
// objects.json: {"format": "ctxmap-objects", "format_version": 1, "objects": [{"instance",
//   "class", "movability", "explanation", "centroid": [x, y], "footprint": [[x, y], ...] (convex
//   hull, CCW), "box": {"center": [x, y], "size": [along yaw, across], "yaw"}, "points",
//   "views"}]}.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/fusion/fusion.hpp"
#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::fusion {

inline constexpr int kSemanticMapFormatVersion = 1;
inline constexpr int kObjectsFormatVersion = 1;

// Class names by id: [0] = unlabeled, then the other classes of `points` sorted by name.
std::vector<std::string> class_table(const std::vector<SemanticPoint>& points);

// Throws core::Error naming the file if a point's class is not in the table or a name holds a
// line break.
void write_semantic_ply(const std::filesystem::path& path, const std::vector<SemanticPoint>& points,
                        const std::vector<std::string>& class_table);

void write_semantic_csv(const std::filesystem::path& path,
                        const std::vector<SemanticPoint>& points);
// Errors name the file, line and column.
std::vector<SemanticPoint> read_semantic_csv(const std::filesystem::path& path);

void write_objects_json(const std::filesystem::path& path,
                        const std::vector<ObjectSummary>& objects);
// Checks format and version; errors name the file and the field.
std::vector<ObjectSummary> read_objects_json(const std::filesystem::path& path);

}  // namespace ctxmap::fusion
