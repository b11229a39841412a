#include "engine/io/ply.h"

#include <bit>
#include <cstring>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/image_io.h"

namespace sgf::io {
namespace {

bool ParseType(const std::string& word, PlyType* type) {
    static const std::pair<const char*, PlyType> kNames[] = {
        {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},
        {"uchar", PlyType::kUInt8},    {"uint8", PlyType::kUInt8},
        {"short", PlyType::kInt16},    {"int16", PlyType::kInt16},
        {"ushort", PlyType::kUInt16},  {"uint16", PlyType::kUInt16},
        {"int", PlyType::kInt32},      {"int32", PlyType::kInt32},
        {"uint", PlyType::kUInt32},    {"uint32", PlyType::kUInt32},
        {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32},
        {"double", PlyType::kFloat64}, {"float64", PlyType::kFloat64}};
    for (const auto& [name, t] : kNames) {
        if (word == name) {
            *type = t;
            return true;
        }
    }
    return false;
}

std::size_t TypeSize(PlyType type) {
    switch (type) {
        case PlyType::kInt8:
        case PlyType::kUInt8:
            return 1;
        case PlyType::kInt16:
        case PlyType::kUInt16:
            return 2;
        case PlyType::kInt32:
        case PlyType::kUInt32:
        case PlyType::kFloat32:
            return 4;
        case PlyType::kFloat64:
            return 8;
    }
    return 0;
}

template <typename T>
T Load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

double DecodeBinary(PlyType type, const std::uint8_t* p) {
    static_assert(std::endian::native == std::endian::little, "binary PLY is read little-endian");
    switch (type) {
        case PlyType::kInt8:
            return Load<std::int8_t>(p);
        case PlyType::kUInt8:
            return Load<std::uint8_t>(p);
        case PlyType::kInt16:
            return Load<std::int16_t>(p);
        case PlyType::kUInt16:
            return Load<std::uint16_t>(p);
        case PlyType::kInt32:
            return Load<std::int32_t>(p);
        case PlyType::kUInt32:
            return Load<std::uint32_t>(p);
        case PlyType::kFloat32:
            return Load<float>(p);
        case PlyType::kFloat64:
            return Load<double>(p);
    }
    return 0.0;
}

}  // namespace

// =============================================================================================
// Header
// =============================================================================================

PlyFile PlyFile::Read(const std::string& path) { return Parse(ReadBinaryFile(path), path); }

PlyFile PlyFile::Parse(std::vector<std::uint8_t> bytes, const std::string& name) {
    PlyFile ply;
    ply.name_ = name;
    const std::string marker = "end_header";
    const std::string head(bytes.begin(),
                           bytes.begin() + std::min<std::size_t>(bytes.size(), 65536));
    const std::size_t end = head.find(marker);
    if (head.rfind("ply", 0) != 0 || end == std::string::npos) {
        throw InputError(name, std::nullopt, "not a PLY file (no 'ply' magic or 'end_header')");
    }
    std::size_t data = end + marker.size();
    if (data < head.size() && head[data] == '\r') ++data;
    if (data < head.size() && head[data] == '\n') ++data;
    std::istringstream lines(head.substr(0, end));
    std::string line;
    bool have_format = false;
    while (std::getline(lines, line)) {
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "format") {
            std::string format;
            words >> format;
            if (format == "ascii") {
                ply.binary_ = false;
            } else if (format != "binary_little_endian") {
                throw InputError(name, std::nullopt, "unsupported PLY format '" + format + "'");
            }
            have_format = true;
        } else if (keyword == "element") {
            PlyElement element;
            long long count = -1;
            words >> element.name >> count;
            if (element.name.empty() || count < 0) {
                throw InputError(name, std::nullopt, "bad PLY element line '" + line + "'");
            }
            element.count = static_cast<std::size_t>(count);
            ply.elements_.push_back(element);
        } else if (keyword == "property") {
            if (ply.elements_.empty()) {
                throw InputError(name, std::nullopt, "PLY property before any element");
            }
            PlyProperty property;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string count_type, item_type;
                words >> count_type >> item_type;
                property.is_list = true;
                if (!ParseType(count_type, &property.count_type) ||
                    !ParseType(item_type, &property.type)) {
                    throw InputError(name, std::nullopt, "bad PLY list property '" + line + "'");
                }
            } else if (!ParseType(type, &property.type)) {
                throw InputError(name, std::nullopt, "unknown PLY type in '" + line + "'");
            }
            words >> property.name;
            ply.elements_.back().properties.push_back(property);
        }
    }
    if (!have_format) throw InputError(name, std::nullopt, "PLY header has no format line");
    ply.bytes_ = std::move(bytes);
    ply.data_offset_ = data;
    if (ply.binary_) {
        // Offsets of each element; lists force a walk over the rows.
        std::size_t offset = data;
        for (const PlyElement& e : ply.elements_) {
            ply.element_offsets_.push_back(offset);
            bool has_list = false;
            std::size_t stride = 0;
            for (const PlyProperty& p : e.properties) {
                has_list |= p.is_list;
                stride += TypeSize(p.type);
            }
            if (!has_list) {
                offset += stride * e.count;
            } else {
                for (std::size_t r = 0; r < e.count; ++r) {
                    for (const PlyProperty& p : e.properties) {
                        if (!p.is_list) {
                            offset += TypeSize(p.type);
                            continue;
                        }
                        if (offset + TypeSize(p.count_type) > ply.bytes_.size()) break;
                        const auto n = static_cast<std::size_t>(
                            DecodeBinary(p.count_type, ply.bytes_.data() + offset));
                        offset += TypeSize(p.count_type) + n * TypeSize(p.type);
                    }
                }
            }
            if (offset > ply.bytes_.size()) {
                throw InputError(name, std::nullopt,
                                 "truncated PLY: element '" + e.name + "' needs more data");
            }
        }
    }
    return ply;
}

// =============================================================================================
// Data
// =============================================================================================

const PlyElement* PlyFile::Element(const std::string& name) const {
    for (const PlyElement& e : elements_) {
        if (e.name == name) return &e;
    }
    return nullptr;
}

bool PlyFile::Has(const std::string& element, const std::string& property) const {
    const PlyElement* e = Element(element);
    if (!e) return false;
    for (const PlyProperty& p : e->properties) {
        if (p.name == property) return true;
    }
    return false;
}

PlyFile::Located PlyFile::Locate(const std::string& element, const std::string& property) const {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
        if (elements_[e].name != element) continue;
        for (std::size_t p = 0; p < elements_[e].properties.size(); ++p) {
            if (elements_[e].properties[p].name == property) return {e, p};
        }
    }
    throw InputError(name_, std::nullopt,
                     "PLY has no property '" + property + "' in element '" + element + "'");
}

template <typename Fn>
void PlyFile::Walk(std::size_t e, Fn&& fn) const {
    const PlyElement& element = elements_[e];
    std::vector<double> list;
    if (binary_) {
        std::size_t offset = element_offsets_[e];
        for (std::size_t r = 0; r < element.count; ++r) {
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& prop = element.properties[p];
                if (!prop.is_list) {
                    fn(r, p, DecodeBinary(prop.type, bytes_.data() + offset), list);
                    offset += TypeSize(prop.type);
                    continue;
                }
                const auto n =
                    static_cast<std::size_t>(DecodeBinary(prop.count_type, bytes_.data() + offset));
                offset += TypeSize(prop.count_type);
                list.resize(n);
                for (std::size_t k = 0; k < n; ++k, offset += TypeSize(prop.type)) {
                    list[k] = DecodeBinary(prop.type, bytes_.data() + offset);
                }
                fn(r, p, 0.0, list);
            }
        }
        return;
    }
    // ASCII: skip the rows of earlier elements, then read ours.
    std::istringstream in(std::string(bytes_.begin() + data_offset_, bytes_.end()));
    std::string row;
    for (std::size_t before = 0; before < e; ++before) {
        for (std::size_t r = 0; r < elements_[before].count; ++r) std::getline(in, row);
    }
    for (std::size_t r = 0; r < element.count; ++r) {
        if (!std::getline(in, row)) {
            throw InputError(
                name_, std::nullopt,
                "truncated PLY: element '" + element.name + "' has fewer rows than declared");
        }
        std::istringstream words(row);
        for (std::size_t p = 0; p < element.properties.size(); ++p) {
            double v = 0.0;
            if (!element.properties[p].is_list) {
                if (!(words >> v)) throw InputError(name_, std::nullopt, "bad PLY row: " + row);
                fn(r, p, v, list);
                continue;
            }
            std::size_t n = 0;
            if (!(words >> n)) throw InputError(name_, std::nullopt, "bad PLY row: " + row);
            list.resize(n);
            for (std::size_t k = 0; k < n; ++k) {
                if (!(words >> list[k]))
                    throw InputError(name_, std::nullopt, "bad PLY row: " + row);
            }
            fn(r, p, 0.0, list);
        }
    }
}

std::vector<double> PlyFile::Column(const std::string& element, const std::string& property) const {
    const Located at = Locate(element, property);
    const PlyElement& e = elements_[at.element];
    std::vector<double> out(e.count);
    bool fixed_stride = binary_;
    std::size_t stride = 0, field_offset = 0;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        fixed_stride &= !e.properties[p].is_list;
        if (p == at.property) field_offset = stride;
        stride += TypeSize(e.properties[p].type);
    }
    if (fixed_stride) {  // the common case: decode straight from the rows
        const std::uint8_t* base = bytes_.data() + element_offsets_[at.element] + field_offset;
        const PlyType type = e.properties[at.property].type;
        for (std::size_t r = 0; r < e.count; ++r) out[r] = DecodeBinary(type, base + r * stride);
        return out;
    }
    Walk(at.element, [&](std::size_t r, std::size_t p, double v, const std::vector<double>&) {
        if (p == at.property) out[r] = v;
    });
    return out;
}

std::vector<std::vector<std::int64_t>> PlyFile::ListColumn(const std::string& element,
                                                           const std::string& property) const {
    const Located at = Locate(element, property);
    std::vector<std::vector<std::int64_t>> out(elements_[at.element].count);
    Walk(at.element, [&](std::size_t r, std::size_t p, double, const std::vector<double>& list) {
        if (p != at.property) return;
        out[r].assign(list.begin(), list.end());
    });
    return out;
}

}  // namespace sgf::io
