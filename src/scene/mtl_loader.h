// Wavefront material libraries (.mtl), the files an OBJ names with `mtllib`.
//
// Read:     newmtl NAME    starts a material; the name is the rest of the line, spaces and all
//           Kd r [g b]     diffuse reflectance (one number: grey)
//           Ka r [g b]     ambient reflectance
//           Ks r [g b]     specular reflectance
//           Ns n           specular exponent
// Ignored:  everything else: texture maps (map_*, bump, disp, decal, refl), d, Tr, illum, Ni,
//           Ke, Tf, the PBR extensions, … with one warning per kind of statement.
// A material file never stops a model from loading: a bad value is a warning and its
// statement is ignored; blocks past the caps of limits.h (kMaxMtlMaterials) are left out.
// The lexical rules are OBJ's (scene/obj_lines.h).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "math/vec3.h"
#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/material.h"
#include "scene/source_location.h"

namespace rt {

// One `newmtl` block: what its statements set (what they leave out stays nullopt).
struct MtlMaterial {
  std::string name;
  std::optional<Color> ka, kd, ks;
  std::optional<double> ns;
};

// The materials of one file, in file order, and its warnings.
struct MtlLibrary {
  std::vector<MtlMaterial> materials;
  std::vector<ParseError> warnings;
};

// What the material files of one model may still hold (scene/limits.h), shared by its files:
// a block past it is left out with one warning, and so is every block after it (`full`).
struct MtlRoom {
  std::size_t blocks = kMaxMtlMaterials;
  std::size_t name_bytes = kMaxMtlNameBytes;
  bool full = false;
};

// Parses MTL text; `file_name` is used in warning locations. `warned` holds the kinds of
// statement already warned about (shared with the OBJ and its other .mtl files, so each kind
// is said once per model).
MtlLibrary parse_mtl(std::string_view text, const std::string& file_name,
                     std::set<std::string>& warned);
// The same for a file being read (LineBlocks over a SourceStream, Joins::Backslash): a block
// at a time. The caller checks blocks.error(): a file that stops on an error is not whole.
// `room` is what the model's files may still hold (the file's own caps when not given).
MtlLibrary parse_mtl(LineBlocks& blocks, const std::string& file_name,
                     std::set<std::string>& warned, MtlRoom* room = nullptr);

// The project's material for an MTL block (README, "Model files"): `base` with
//     color = Kd,  diffuse = 1,  ambient = mean(Ka),  specular = mean(Ks),  shininess = Ns,
// each only where the block gives that statement, and named `name`.
Material to_material(const MtlMaterial& mtl, const Material& base);

}  // namespace rt
