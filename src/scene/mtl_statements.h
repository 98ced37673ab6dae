// What an MTL file says as written, beside tinyobjloader's material_t: which statements each
// material has (tinyobjloader reads "Pr 0" and no Pr alike) and each texture statement's options
// and file name (tinyobjloader takes an option it does not know, and everything after it or
// after the name, as the file name: "map_Kd -cc on tex.png" names '-cc on tex.png').
#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_obj_loader.h>

namespace voltex {

struct MtlTextureOption {
    std::string name;                    // "-cc", "-mm", ...
    std::vector<std::string> arguments;  // as written
    bool afterFileName = false;          // written after the file name
};

struct MtlTextureStatement {
    std::string file;  // the file name with the options taken out ("" when there is none)
    std::vector<MtlTextureOption> options;
};

struct MtlMaterialStatements {
    std::set<std::string> keywords;                      // every statement of the material
    std::map<std::string, MtlTextureStatement> textures;  // map_Kd, bump, ... (the last one written)
};

// A texture statement's arguments ("-s 2 2 tex.png"): the options of the MTL specification (and
// -colorspace) with their arguments, and the file name, which keeps its inner spaces.
MtlTextureStatement parseTextureStatement(std::string_view arguments);

// Every material of an MTL text by its newmtl name (a UTF-8 byte order mark is skipped).
std::map<std::string, MtlMaterialStatements> scanMtl(std::string_view text);

// The scalar statements of `m` that change how it looks and that Voltex does not draw, with
// their values ("illum 7 (refraction with Fresnel), Ni 1.5 (index of refraction)"), or "".
// Ka, Ks and Ns are not among them: Blinn-Phong terms with no place in the PBR model (Ns gives
// the roughness without a Pr).
std::string ignoredMtlScalars(const tinyobj::material_t& m, const MtlMaterialStatements& written);

// The texture options written on the statements Voltex draws (map_Kd, map_d, bump, norm, map_Ke)
// that it does not apply ("map_Kd -cc on, -mm 0.5 2; bump -imfchan r"), or "". Applied are -o, -s
// and -clamp on the base colour (map_d's only without a map_Kd), normal and emission maps, and -bm
// on bump maps. Options that change nothing (-blendu on, -cc off, -mm 0 1) are left out.
std::string unappliedTextureOptions(const MtlMaterialStatements& written, bool hasDiffuseMap);

// Sets -o, -s, -clamp and -bm of `option` as `statement` writes them. tinyobjloader's values can
// be wrong: it reads -o, -s and -t as three numbers whatever follows ("-s 2 2 tex.png" takes the
// file name as the third), and stops at an option it does not know (-cc) or at the file name.
void applyWrittenOptions(tinyobj::texture_option_t& option, const MtlTextureStatement& statement);

// The texture statement that tinyobjloader reads into a slot: map_Bump, map_bump and bump all
// fill bump_texname. Null when the material has none.
const MtlTextureStatement* textureStatement(const MtlMaterialStatements& written, const std::string& keyword);

// "\xEF\xBB\xBF" at the start of an OBJ or MTL (Windows editors write one) made the first
// statement unknown to tinyobjloader, which skips it without a word (a lost mtllib, vertex).
std::string_view withoutByteOrderMark(std::string_view text);

// The text of an OBJ or MTL as Voltex's own scans read it: without a byte-order mark, and every
// line ending ("\r\n", or a lone "\r" as classic Mac OS writes) a "\n". tinyobjloader ends a
// line at a lone "\r" too; the scans, which split at "\n", saw such a file as one line, so its
// statements reached tinyobjloader unchecked (a vw joint of 1e40: undefined behaviour).
std::string objText(std::string_view bytes);

}  // namespace voltex
