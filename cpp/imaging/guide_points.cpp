#include "imaging/guide_points.h"
#include "io/errors.h"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

namespace heart
{
std::filesystem::path guide_point_file(const std::filesystem::path& folder, int frame)
{
  return folder / fmt::format("GPFile_{:03d}.txt", frame);
}

GuidePoints read_guide_points(const std::filesystem::path& folder, int frame)
{
  const std::filesystem::path file = guide_point_file(folder, frame);
  std::ifstream in(file);
  if (!in)
    throw InputError(fmt::format("cannot open the reference contour file '{}'", file.string()));
  // The RV endocardium is drawn as free wall and septum.
  const std::map<std::string, HeartSurface> surfaces = {
      {"LV_ENDOCARDIAL", HeartSurface::lv_endocardium},
      {"LV_EPICARDIAL", HeartSurface::lv_epicardium},
      {"RV_FREEWALL", HeartSurface::rv_endocardium},
      {"RV_SEPTUM", HeartSurface::rv_endocardium},
      {"RV_EPICARDIAL", HeartSurface::rv_epicardium}};
  GuidePoints points;
  std::string line;
  std::getline(in, line); // header
  for (int number = 2; std::getline(in, line); ++number)
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::istringstream fields(line);
    Vec3 x;
    std::string type;
    int slice;
    if (!(fields >> x[0] >> x[1] >> x[2] >> type >> slice))
      throw InputError(fmt::format("'{}' line {}: expected x y z, a contour type and a slice id",
                                   file.string(), number));
    // SAX_ and LAX_ contours of the same surface count alike.
    const auto underscore = type.find('_');
    const std::string kind = underscore == std::string::npos ? type : type.substr(underscore + 1);
    if (const auto s = surfaces.find(kind);
        s != surfaces.end() && (type.starts_with("SAX_") || type.starts_with("LAX_")))
    {
      points.surface[static_cast<int>(s->second)].push_back(x);
      points.slice[static_cast<int>(s->second)].push_back(slice);
    }
  }
  return points;
}

GuidePoints moved_with_slices(const GuidePoints& points, const std::vector<SliceGeometry>& acquired,
                              const std::vector<SliceGeometry>& corrected)
{
  GuidePoints moved = points;
  for (std::vector<Vec3>& surface : moved.surface)
    for (Vec3& x : surface)
    {
      std::optional<std::size_t> on;
      double nearest = 0;
      for (std::size_t k = 0; k < acquired.size(); ++k)
        if (const double off = std::abs(acquired[k].pixel(x)[2]);
            acquired[k].holds(x) and (!on or off < nearest))
          on = k, nearest = off;
      if (on)
        x = x + (corrected[*on].origin - acquired[*on].origin);
    }
  return moved;
}

std::optional<int> end_systolic_frame(const std::filesystem::path& folder, int frames)
{
  std::optional<int> smallest;
  double least = 0;
  for (int frame = 1; frame < frames; ++frame)
  {
    if (!std::filesystem::exists(guide_point_file(folder, frame)))
      continue;
    const GuidePoints points = read_guide_points(folder, frame);
    const std::vector<Vec3>& lv = points.surface[0];
    if (lv.empty())
      continue;
    Vec3 c{0, 0, 0};
    for (const Vec3& x : lv)
      c = c + (1.0 / lv.size()) * x;
    double rms = 0;
    for (const Vec3& x : lv)
      rms += dot(x - c, x - c) / lv.size();
    if (!smallest || rms < least)
      smallest = frame, least = rms;
  }
  return smallest;
}
} // namespace heart
