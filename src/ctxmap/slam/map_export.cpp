#include "ctxmap/slam/map_export.hpp"

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"

namespace ctxmap::slam {

io::MapServerMap to_map_server(const OccupancyGrid& grid, const std::string& image_file) {
  io::MapServerMap m;
  m.image_file = image_file;
  m.resolution = grid.resolution();
  m.origin = core::Vec3(grid.origin_x(), grid.origin_y(), 0.0);
  m.negate = false;
  m.occupied_thresh = 0.65;
  m.free_thresh = 0.196;
  m.mode = "trinary";
  m.image = cv::Mat(grid.height(), grid.width(), CV_8UC1, cv::Scalar(205));
  for (int cy = 0; cy < grid.height(); ++cy) {
    std::uint8_t* row = m.image.ptr<std::uint8_t>(grid.height() - 1 - cy);
    for (int cx = 0; cx < grid.width(); ++cx) {
      const CellState s = grid.state(cx, cy);
      if (s == CellState::kOccupied)
        row[cx] = 0;
      else if (s == CellState::kFree)
        row[cx] = 254;
    }
  }
  return m;
}

void write_occupancy_map(const std::filesystem::path& yaml_path, const OccupancyGrid& grid) {
  std::filesystem::path pgm = yaml_path;
  pgm.replace_extension(".pgm");
  io::write_map_server(yaml_path, pgm, to_map_server(grid, pgm.filename().string()));
}

void write_gm_points(const std::filesystem::path& path, const std::vector<GmPoint>& points) {
  std::string out = "x,y,frame,laser,hits\n";
  out.reserve(out.size() + points.size() * 40);
  for (const GmPoint& g : points) {
    out += io::format_double(g.p.x()) + "," + io::format_double(g.p.y()) + "," +
           std::to_string(g.frame) + "," + std::to_string(g.laser) + "," + std::to_string(g.hits) +
           "\n";
  }
  io::write_file_atomic(path, out);
}

std::vector<GmPoint> read_gm_points(const std::filesystem::path& path) {
  io::CsvReader csv(path);
  csv.expect_header({"x", "y", "frame", "laser", "hits"});
  std::vector<GmPoint> out;
  while (csv.next())
    out.push_back({core::Vec2(csv.get_double(0), csv.get_double(1)), csv.get_int(2), csv.get_int(3),
                   csv.get_int(4)});
  return out;
}

}  // namespace ctxmap::slam
