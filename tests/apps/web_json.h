// web.json ("hexweb-web/1") and OBJ read into the test oracles' types (tests/oracles.h), with
// nlohmann::json only: nothing of hexweb's readers.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/oracles.h"

namespace hexweb::oracle {

inline Web webFromJson(const nlohmann::json& j) {
  Web w;
  for (const auto& v : j.at("vertices")) w.V.emplace_back(v[0], v[1], v[2]);
  const auto& ij = j.at("ij");
  for (size_t k = 0; k < ij.size(); ++k)
    w.ij[{ij[k][0].get<int>(), ij[k][1].get<int>()}] = static_cast<int>(k);
  w.period = j.value("period", 0);
  for (const auto& t : j.at("triangles")) w.T.push_back({t[0], t[1], t[2]});
  for (const auto& pl : j.at("polylines")) {
    Web::Polyline p;
    p.family = pl.at("family").get<int>();
    p.vertices = pl.at("vertices").get<std::vector<int>>();
    p.closed = pl.value("closed", false);
    if (pl.contains("properties"))
      p.properties = pl.at("properties").get<std::vector<std::string>>();
    w.polylines.push_back(std::move(p));
  }
  return w;
}

inline Web readWebJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return webFromJson(nlohmann::json::parse(in));
}

// "v x y z" and "f a b c" lines (1-based; "a/b/c" forms keep the vertex index).
inline Mesh readObj(const std::filesystem::path& p) {
  Mesh m;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      double x, y, z;
      s >> x >> y >> z;
      m.V.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::array<int, 3> f;
      for (int k = 0; k < 3; ++k) {
        std::string tok;
        s >> tok;
        f[k] = std::stoi(tok.substr(0, tok.find('/'))) - 1;
      }
      m.F.push_back(f);
    }
  }
  return m;
}

}  // namespace hexweb::oracle
