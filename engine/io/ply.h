#pragma once
/// A reader for PLY files (ascii and binary little-endian), enough for the meshes and surfel
/// clouds in this field: the synthetic ground-truth mesh, segments.ply, ScanNet and 3RScan PLYs.

#include <cstdint>
#include <string>
#include <vector>

namespace sgf::io {

/// Scalar types of PLY properties.
enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

/// One property of an element; list properties have a count type and an item type.
struct PlyProperty {
    std::string name;
    PlyType type = PlyType::kFloat32;  ///< scalar type, or list item type
    bool is_list = false;
    PlyType count_type = PlyType::kUInt8;  ///< list length type
};

/// One element ("vertex", "face") with its rows.
struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<PlyProperty> properties;
};

/// A parsed PLY file. Columns are decoded on request from the stored rows.
class PlyFile {
public:
    /// Reads and parses `path`; throws InputError naming the file and the reason (not a PLY,
    /// unsupported format, truncated data, bad header).
    static PlyFile Read(const std::string& path);
    /// Parses PLY bytes; `name` labels errors.
    static PlyFile Parse(std::vector<std::uint8_t> bytes, const std::string& name);

    const std::vector<PlyElement>& elements() const { return elements_; }
    /// The element called `name`, or nullptr.
    const PlyElement* Element(const std::string& name) const;
    /// True when element `element` has a property `property`.
    bool Has(const std::string& element, const std::string& property) const;
    /// A scalar property of every row as double; throws InputError when absent.
    std::vector<double> Column(const std::string& element, const std::string& property) const;
    /// A list property (e.g. face vertex_indices) of every row; throws InputError when absent.
    std::vector<std::vector<std::int64_t>> ListColumn(const std::string& element,
                                                      const std::string& property) const;

private:
    struct Located {
        std::size_t element = 0;
        std::size_t property = 0;
    };
    Located Locate(const std::string& element, const std::string& property) const;
    /// Visits every value of element `e` in file order: fn(row, property, value or list).
    template <typename Fn>
    void Walk(std::size_t e, Fn&& fn) const;

    std::string name_;
    bool binary_ = true;
    std::vector<PlyElement> elements_;
    std::vector<std::uint8_t> bytes_;
    std::size_t data_offset_ = 0;
    std::vector<std::size_t> element_offsets_;  ///< binary: byte offset of each element's rows
};

}  // namespace sgf::io
