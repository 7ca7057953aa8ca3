// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/arena.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace boundloc::sim {

namespace bc = boundloc::camera;

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

bool unquote(std::string& s) {
  if (s.size() >= 2 && ((s.front() == '\'' && s.back() == '\'') || (s.front() == '"' && s.back() == '"'))) {
    s = s.substr(1, s.size() - 2);
    return true;
  }
  // An opening quote without its closing one.
  return s.empty() || (s.front() != '\'' && s.front() != '"');
}

// Removes a comment: '#' at the start or after a blank, outside quotes.
std::string strip_comment(const std::string& line) {
  char q = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == q) q = 0;
    } else if (c == '\'' || c == '"') {
      q = c;
    } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

struct Line {
  std::size_t no;
  int indent;
  std::string text;
};

bool parse_block(const std::vector<Line>& lines, std::size_t& i, int indent, YamlNode& node, std::string& error) {
  node.is_map = true;
  std::size_t list_index = 0;
  while (i < lines.size()) {
    const Line& L = lines[i];
    if (L.indent < indent) return true;
    if (L.indent > indent) {
      error = "line " + std::to_string(L.no) + ": unexpected indentation";
      return false;
    }
    if (L.text.rfind("- ", 0) == 0 || L.text == "-") {
      YamlNode item;
      item.scalar = trim(L.text.substr(1));
      if (!unquote(item.scalar)) {
        error = "line " + std::to_string(L.no) + ": unbalanced quote";
        return false;
      }
      node.map[std::to_string(list_index++)] = item;
      ++i;
      continue;
    }
    // key: value, the key possibly quoted.
    std::size_t colon = std::string::npos;
    char q = 0;
    for (std::size_t k = 0; k < L.text.size(); ++k) {
      const char c = L.text[k];
      if (q) {
        if (c == q) q = 0;
      } else if (c == '\'' || c == '"') {
        q = c;
      } else if (c == ':' && (k + 1 == L.text.size() || L.text[k + 1] == ' ')) {
        colon = k;
        break;
      }
    }
    if (colon == std::string::npos) {
      error = "line " + std::to_string(L.no) + ": expected 'key: value'";
      return false;
    }
    std::string key = trim(L.text.substr(0, colon));
    std::string value = trim(L.text.substr(colon + 1));
    if (!unquote(key) || key.empty()) {
      error = "line " + std::to_string(L.no) + ": bad key";
      return false;
    }
    if (node.map.count(key)) {
      error = "line " + std::to_string(L.no) + ": duplicate key '" + key + "'";
      return false;
    }
    ++i;
    YamlNode child;
    if (value.empty()) {
      if (i < lines.size() && lines[i].indent > indent) {
        if (!parse_block(lines, i, lines[i].indent, child, error)) return false;
      }
      // A key with nothing below it is an empty scalar.
    } else {
      if (!unquote(value)) {
        error = "line " + std::to_string(L.no) + ": unbalanced quote";
        return false;
      }
      child.scalar = value;
    }
    node.map[key] = std::move(child);
  }
  return true;
}

bool read_text(const std::string& path, std::string& text, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "'" + path + "': cannot open";
    return false;
  }
  std::ostringstream s;
  s << f.rdbuf();
  text = s.str();
  return true;
}

bool read_constellations(const std::string& path, std::map<std::string, std::map<int, Vec3d>>& out,
                         std::string& error) {
  std::string text;
  YamlNode root;
  if (!read_text(path, text, error)) return false;
  if (!parse_yaml(text, root, error)) {
    error = "'" + path + "' " + error;
    return false;
  }
  out.clear();
  for (const auto& [cname, cnode] : root.map) {
    if (!cnode.is_map) {
      error = "'" + path + "': '" + cname + "' is not a mapping of ids";
      return false;
    }
    for (const auto& [id, v] : cnode.map) {
      std::vector<double> xyz;
      char* end = nullptr;
      const long n = std::strtol(id.c_str(), &end, 10);
      if (end == id.c_str() || *end != '\0' || n < 0 || n > 1000000) {
        error = "'" + path + "': id '" + id + "' in '" + cname + "' is not a number";
        return false;
      }
      if (v.is_map || !parse_number_list(v.scalar, xyz) || xyz.size() != 3) {
        error = "'" + path + "': '" + cname + "'/'" + id + "' is not a list of 3 numbers";
        return false;
      }
      out[cname][static_cast<int>(n)] = {xyz[0], xyz[1], xyz[2]};
    }
  }
  if (out.empty()) {
    error = "'" + path + "': no constellations";
    return false;
  }
  return true;
}

}  // namespace

bool parse_number_list(const std::string& s0, std::vector<double>& out) {
  std::string s = trim(s0);
  if (!unquote(s)) return false;
  s = trim(s);
  if (s.size() < 2 || s.front() != '[' || s.back() != ']') return false;
  out.clear();
  std::string body = s.substr(1, s.size() - 2);
  if (trim(body).empty()) return true;
  std::stringstream ss(body);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return true;
}

bool parse_yaml(const std::string& text, YamlNode& root, std::string& error) {
  std::vector<Line> lines;
  std::stringstream ss(text);
  std::string raw;
  std::size_t no = 0;
  while (std::getline(ss, raw)) {
    ++no;
    const std::string t = strip_comment(raw);
    if (trim(t).empty()) continue;
    int indent = 0;
    while (static_cast<std::size_t>(indent) < t.size() && t[static_cast<std::size_t>(indent)] == ' ') ++indent;
    if (static_cast<std::size_t>(indent) < t.size() && t[static_cast<std::size_t>(indent)] == '\t') {
      error = "line " + std::to_string(no) + ": tab indentation";
      return false;
    }
    lines.push_back({no, indent, trim(t)});
  }
  root = YamlNode{};
  std::size_t i = 0;
  if (lines.empty()) {
    root.is_map = true;
    return true;
  }
  if (!parse_block(lines, i, lines[0].indent, root, error)) return false;
  if (i != lines.size()) {
    error = "line " + std::to_string(lines[i].no) + ": unexpected indentation";
    return false;
  }
  return true;
}

bool load_miluv_arena(const std::string& dir, ArenaConfig& out, std::string& error) {
  ArenaConfig a;
  if (!read_constellations(dir + "/apriltags_apriltags.yaml", a.tag_constellations, error)) return false;
  if (!read_constellations(dir + "/uwb_anchors.yaml", a.anchor_constellations, error)) return false;
  if (!read_constellations(dir + "/uwb_tags.yaml", a.uwb_tag_arms, error)) return false;
  const std::string cpath = dir + "/realsense_ifo001_intrinsics.yaml";
  std::string text;
  YamlNode root;
  if (!read_text(cpath, text, error)) return false;
  if (!parse_yaml(text, root, error)) {
    error = "'" + cpath + "' " + error;
    return false;
  }
  const auto cam0 = root.map.find("cam0");
  if (cam0 == root.map.end() || !cam0->second.is_map) {
    error = "'" + cpath + "': no 'cam0' mapping";
    return false;
  }
  const auto& m = cam0->second.map;
  auto get_list = [&](const char* key, std::size_t n, std::vector<double>& v) {
    const auto it = m.find(key);
    if (it == m.end() || !parse_number_list(it->second.scalar, v) || v.size() != n) {
      error = "'" + cpath + "': cam0." + key + " must be a list of " + std::to_string(n) + " numbers";
      return false;
    }
    return true;
  };
  std::vector<double> K, D, R;
  if (!get_list("intrinsics", 4, K) || !get_list("distortion_coeffs", 4, D) || !get_list("resolution", 2, R))
    return false;
  const auto model = m.find("camera_model"), dmodel = m.find("distortion_model");
  if (model == m.end() || model->second.scalar != "pinhole" || dmodel == m.end() || dmodel->second.scalar != "radtan") {
    error = "'" + cpath + "': only camera_model pinhole with distortion_model radtan is supported";
    return false;
  }
  a.camera.fx = K[0];
  a.camera.fy = K[1];
  a.camera.cx = K[2];
  a.camera.cy = K[3];
  a.camera.dist = {D[0], D[1], D[2], D[3], 0.0};  // kalibr radtan: k1 k2 p1 p2, OpenCV's order
  if (!(R[0] >= 1 && R[1] >= 1 && R[0] < 100000 && R[1] < 100000)) {
    error = "'" + cpath + "': bad resolution";
    return false;
  }
  a.camera.width = static_cast<std::uint32_t>(R[0]);
  a.camera.height = static_cast<std::uint32_t>(R[1]);
  const bc::CameraError ce = a.camera.check_injective();
  if (ce != bc::CameraError::Ok) {
    error = "'" + cpath + "': " + std::string(bc::camera_error_text(ce));
    return false;
  }
  out = std::move(a);
  return true;
}

bool arena_landmark_map(const ArenaConfig& arena, const std::string& constellation, double tag_size_m,
                        double pos_bound_m, double rot_bound_rad, bc::LandmarkMap& out, std::string& error) {
  const auto it = arena.tag_constellations.find(constellation);
  if (it == arena.tag_constellations.end()) {
    error = "no tag constellation '" + constellation + "'";
    return false;
  }
  out.clear();
  out.set_family(bc::TagFamily::Tag36h11);
  for (const auto& [id, p] : it->second) {
    bc::TagSurvey t;
    t.id = static_cast<std::uint32_t>(id);
    t.size_m = tag_size_m;
    t.p_w = p;
    t.pos_bound_m = pos_bound_m;
    t.rot_bound_rad = rot_bound_rad;
    std::array<double, 3> facing{0, 0, 1}, up{1, 0, 0};
    if (p[2] >= kFloorHeightM) {
      facing = {-p[0], -p[1], 0.0};
      up = {0, 0, 1};
    }
    if (!bc::rotation_from_facing_up(facing, up, t.R_w_tag)) {
      error = "tag " + std::to_string(id) + ": cannot orient (on the arena axis)";
      return false;
    }
    const bc::MapError e = out.add(t);
    if (e != bc::MapError::Ok) {
      error = "tag " + std::to_string(id) + ": " + std::string(bc::map_error_text(e));
      return false;
    }
  }
  return true;
}

std::string format_landmark_map(const bc::LandmarkMap& map) {
  std::ostringstream s;
  s.precision(17);
  s << "boundloc-landmarks 1\nfamily " << bc::family_name(map.family()) << "\n";
  s << "# id size_m  x y z  facing_x facing_y facing_z  up_x up_y up_z  pos_bound_m rot_bound_rad\n";
  for (const bc::TagSurvey& t : map.tags()) {
    // facing = -z_T, up = -y_T (columns of R_w_tag).
    s << "tag " << t.id << ' ' << t.size_m << "  " << t.p_w[0] << ' ' << t.p_w[1] << ' ' << t.p_w[2] << "  "
      << -t.R_w_tag[0][2] << ' ' << -t.R_w_tag[1][2] << ' ' << -t.R_w_tag[2][2] << "  " << -t.R_w_tag[0][1] << ' '
      << -t.R_w_tag[1][1] << ' ' << -t.R_w_tag[2][1] << "  " << t.pos_bound_m << ' ' << t.rot_bound_rad << "\n";
  }
  return s.str();
}

}  // namespace boundloc::sim
