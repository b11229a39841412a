#include "engine/synth/jpeg_encoder.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sgf::synth {
namespace {

// ---------------------------------------------------------------------------------------------
// Tables of ITU T.81 Annex K
// ---------------------------------------------------------------------------------------------

constexpr std::array<int, 64> kLumaQuant = {
    16, 11, 10, 16, 24,  40,  51,  61,  12, 12, 14, 19, 26,  58,  60,  55,
    14, 13, 16, 24, 40,  57,  69,  56,  14, 17, 22, 29, 51,  87,  80,  62,
    18, 22, 37, 56, 68,  109, 103, 77,  24, 35, 55, 64, 81,  104, 113, 92,
    49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99};

constexpr std::array<int, 64> kChromaQuant = {
    17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99, 24, 26, 56, 99, 99, 99,
    99, 99, 47, 66, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99};

constexpr std::array<std::uint8_t, 16> kDcLumaBits = {0, 1, 5, 1, 1, 1, 1, 1,
                                                      1, 0, 0, 0, 0, 0, 0, 0};
constexpr std::array<std::uint8_t, 16> kDcChromaBits = {0, 3, 1, 1, 1, 1, 1, 1,
                                                        1, 1, 1, 0, 0, 0, 0, 0};
constexpr std::array<std::uint8_t, 12> kDcValues = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};

constexpr std::array<std::uint8_t, 16> kAcLumaBits = {0, 2, 1, 3, 3, 2, 4, 3,
                                                      5, 5, 4, 4, 0, 0, 1, 0x7d};
constexpr std::array<std::uint8_t, 162> kAcLumaValues = {
    0x01, 0x02, 0x03, 0x00, 0x04, 0x11, 0x05, 0x12, 0x21, 0x31, 0x41, 0x06, 0x13, 0x51, 0x61,
    0x07, 0x22, 0x71, 0x14, 0x32, 0x81, 0x91, 0xa1, 0x08, 0x23, 0x42, 0xb1, 0xc1, 0x15, 0x52,
    0xd1, 0xf0, 0x24, 0x33, 0x62, 0x72, 0x82, 0x09, 0x0a, 0x16, 0x17, 0x18, 0x19, 0x1a, 0x25,
    0x26, 0x27, 0x28, 0x29, 0x2a, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44, 0x45,
    0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63, 0x64,
    0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a, 0x83,
    0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97, 0x98, 0x99,
    0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4, 0xb5, 0xb6,
    0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca, 0xd2, 0xd3,
    0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe1, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8,
    0xe9, 0xea, 0xf1, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa};

constexpr std::array<std::uint8_t, 16> kAcChromaBits = {0, 2, 1, 2, 4, 4, 3, 4,
                                                        7, 5, 4, 4, 0, 1, 2, 0x77};
constexpr std::array<std::uint8_t, 162> kAcChromaValues = {
    0x00, 0x01, 0x02, 0x03, 0x11, 0x04, 0x05, 0x21, 0x31, 0x06, 0x12, 0x41, 0x51, 0x07, 0x61,
    0x71, 0x13, 0x22, 0x32, 0x81, 0x08, 0x14, 0x42, 0x91, 0xa1, 0xb1, 0xc1, 0x09, 0x23, 0x33,
    0x52, 0xf0, 0x15, 0x62, 0x72, 0xd1, 0x0a, 0x16, 0x24, 0x34, 0xe1, 0x25, 0xf1, 0x17, 0x18,
    0x19, 0x1a, 0x26, 0x27, 0x28, 0x29, 0x2a, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44,
    0x45, 0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63,
    0x64, 0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a,
    0x82, 0x83, 0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97,
    0x98, 0x99, 0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4,
    0xb5, 0xb6, 0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca,
    0xd2, 0xd3, 0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7,
    0xe8, 0xe9, 0xea, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa};

// AAN scale factors: the float DCT's outputs are off by these (times 8) per row and column.
constexpr std::array<float, 8> kAanScale = {1.0f, 1.387039845f, 1.306562965f, 1.175875602f,
                                            1.0f, 0.785694958f, 0.541196100f, 0.275899379f};

// kZigzag[k] = natural (row-major) index of the k-th coefficient in zig-zag order.
std::array<int, 64> MakeZigzag() {
    std::array<int, 64> z{};
    int k = 0;
    for (int s = 0; s < 15; ++s) {
        const int r_lo = std::max(0, s - 7), r_hi = std::min(s, 7);
        if (s % 2 == 0) {
            for (int r = r_hi; r >= r_lo; --r) z[k++] = r * 8 + (s - r);
        } else {
            for (int r = r_lo; r <= r_hi; ++r) z[k++] = r * 8 + (s - r);
        }
    }
    return z;
}
const std::array<int, 64> kZigzag = MakeZigzag();

struct HuffTable {
    std::array<std::uint16_t, 256> code{};
    std::array<std::uint8_t, 256> size{};
};

HuffTable BuildHuffman(const std::uint8_t* bits, const std::uint8_t* values) {
    HuffTable t;
    int code = 0, k = 0;
    for (int len = 1; len <= 16; ++len) {
        for (int i = 0; i < bits[len - 1]; ++i, ++k) {
            t.code[values[k]] = static_cast<std::uint16_t>(code++);
            t.size[values[k]] = static_cast<std::uint8_t>(len);
        }
        code <<= 1;
    }
    return t;
}

// ---------------------------------------------------------------------------------------------
// Bit writer and block coder
// ---------------------------------------------------------------------------------------------

class Writer {
public:
    explicit Writer(std::vector<std::uint8_t>* out) : out_(out) {}
    void Byte(int b) { out_->push_back(static_cast<std::uint8_t>(b)); }
    void Word(int w) {
        Byte(w >> 8);
        Byte(w & 0xff);
    }
    void Bits(std::uint32_t code, int size) {
        acc_ = (acc_ << size) | (code & ((1u << size) - 1u));
        count_ += size;
        while (count_ >= 8) {
            const int b = static_cast<int>((acc_ >> (count_ - 8)) & 0xff);
            Byte(b);
            if (b == 0xff) Byte(0);  // byte stuffing
            count_ -= 8;
        }
    }
    void Flush() {
        if (count_ > 0) Bits(0x7f, 8 - count_);  // pad with ones
    }

private:
    std::vector<std::uint8_t>* out_;
    std::uint32_t acc_ = 0;
    int count_ = 0;
};

void ForwardDct8(float* d, int stride) {
    const float tmp0 = d[0] + d[7 * stride], tmp7 = d[0] - d[7 * stride];
    const float tmp1 = d[stride] + d[6 * stride], tmp6 = d[stride] - d[6 * stride];
    const float tmp2 = d[2 * stride] + d[5 * stride], tmp5 = d[2 * stride] - d[5 * stride];
    const float tmp3 = d[3 * stride] + d[4 * stride], tmp4 = d[3 * stride] - d[4 * stride];
    float tmp10 = tmp0 + tmp3, tmp13 = tmp0 - tmp3, tmp11 = tmp1 + tmp2, tmp12 = tmp1 - tmp2;
    d[0] = tmp10 + tmp11;
    d[4 * stride] = tmp10 - tmp11;
    const float z1 = (tmp12 + tmp13) * 0.707106781f;
    d[2 * stride] = tmp13 + z1;
    d[6 * stride] = tmp13 - z1;
    tmp10 = tmp4 + tmp5;
    tmp11 = tmp5 + tmp6;
    tmp12 = tmp6 + tmp7;
    const float z5 = (tmp10 - tmp12) * 0.382683433f;
    const float z2 = 0.541196100f * tmp10 + z5;
    const float z4 = 1.306562965f * tmp12 + z5;
    const float z3 = tmp11 * 0.707106781f;
    const float z11 = tmp7 + z3, z13 = tmp7 - z3;
    d[5 * stride] = z13 + z2;
    d[3 * stride] = z13 - z2;
    d[stride] = z11 + z4;
    d[7 * stride] = z11 - z4;
}

int BitLength(int v) {
    const auto a = static_cast<unsigned>(std::abs(v));
    return a == 0 ? 0 : 32 - __builtin_clz(a);
}

// Transforms, quantises and Huffman-codes one level-shifted 8x8 block; returns its DC.
int CodeBlock(Writer& w, float* block, const std::array<float, 64>& divisors, int prev_dc,
              const HuffTable& dc, const HuffTable& ac) {
    for (int r = 0; r < 8; ++r) ForwardDct8(block + 8 * r, 1);
    for (int c = 0; c < 8; ++c) ForwardDct8(block + c, 8);
    std::array<int, 64> q{};
    for (int k = 0; k < 64; ++k) {
        // Rounds half away from zero: v + 0.5 or v - 0.5, then truncation. Without a branch,
        // whose sign the coefficients make unpredictable.
        const float v = block[kZigzag[k]] * divisors[kZigzag[k]];
        q[k] = static_cast<int>(v + std::copysign(0.5f, v));
    }
    const int diff = q[0] - prev_dc;
    const int dc_size = BitLength(diff);
    w.Bits(dc.code[dc_size], dc.size[dc_size]);
    if (dc_size) w.Bits(static_cast<std::uint32_t>(diff < 0 ? diff - 1 : diff), dc_size);
    int last = 63;
    while (last > 0 && q[last] == 0) --last;
    int run = 0;
    for (int k = 1; k <= last; ++k) {
        if (q[k] == 0) {
            ++run;
            continue;
        }
        for (; run >= 16; run -= 16) w.Bits(ac.code[0xf0], ac.size[0xf0]);
        const int size = BitLength(q[k]);
        const int symbol = (run << 4) | size;
        w.Bits(ac.code[symbol], ac.size[symbol]);
        w.Bits(static_cast<std::uint32_t>(q[k] < 0 ? q[k] - 1 : q[k]), size);
        run = 0;
    }
    if (last < 63) w.Bits(ac.code[0], ac.size[0]);
    return q[0];
}

// ---------------------------------------------------------------------------------------------
// Headers
// ---------------------------------------------------------------------------------------------

std::array<int, 64> ScaledQuant(const std::array<int, 64>& base, int quality) {
    const int scale = quality < 50 ? 5000 / quality : 200 - 2 * quality;
    std::array<int, 64> q{};
    for (int i = 0; i < 64; ++i) q[i] = std::clamp((base[i] * scale + 50) / 100, 1, 255);
    return q;
}

std::array<float, 64> Divisors(const std::array<int, 64>& q) {
    std::array<float, 64> d{};
    for (int r = 0; r < 8; ++r) {
        for (int c = 0; c < 8; ++c) {
            d[r * 8 + c] =
                1.0f / (static_cast<float>(q[r * 8 + c]) * kAanScale[r] * kAanScale[c] * 8.0f);
        }
    }
    return d;
}

void WriteHeaders(Writer& w, int width, int height, const std::array<int, 64>& ql,
                  const std::array<int, 64>& qc) {
    w.Word(0xffd8);
    const int jfif[] = {0xff, 0xe0, 0, 16, 'J', 'F', 'I', 'F', 0, 1, 1, 0, 0, 1, 0, 1, 0, 0};
    for (int b : jfif) w.Byte(b);
    w.Word(0xffdb);
    w.Word(2 + 2 * 65);
    for (int t = 0; t < 2; ++t) {
        w.Byte(t);
        for (int k = 0; k < 64; ++k) w.Byte((t == 0 ? ql : qc)[kZigzag[k]]);
    }
    w.Word(0xffc0);
    w.Word(17);
    w.Byte(8);
    w.Word(height);
    w.Word(width);
    w.Byte(3);
    const int components[3][3] = {{1, 0x22, 0}, {2, 0x11, 1}, {3, 0x11, 1}};
    for (const auto& c : components) {
        for (int b : c) w.Byte(b);
    }
    struct Dht {
        int id;
        const std::uint8_t* bits;
        const std::uint8_t* values;
        int count;
    };
    const Dht tables[] = {{0x00, kDcLumaBits.data(), kDcValues.data(), 12},
                          {0x10, kAcLumaBits.data(), kAcLumaValues.data(), 162},
                          {0x01, kDcChromaBits.data(), kDcValues.data(), 12},
                          {0x11, kAcChromaBits.data(), kAcChromaValues.data(), 162}};
    for (const Dht& t : tables) {
        w.Word(0xffc4);
        w.Word(2 + 1 + 16 + t.count);
        w.Byte(t.id);
        for (int i = 0; i < 16; ++i) w.Byte(t.bits[i]);
        for (int i = 0; i < t.count; ++i) w.Byte(t.values[i]);
    }
    w.Word(0xffda);
    w.Word(12);
    w.Byte(3);
    const int scan[3][2] = {{1, 0x00}, {2, 0x11}, {3, 0x11}};
    for (const auto& s : scan) {
        w.Byte(s[0]);
        w.Byte(s[1]);
    }
    w.Byte(0);
    w.Byte(63);
    w.Byte(0);
}

// One 16x16 macro block in YCbCr (level-shifted), edge pixels replicated.
struct Mcu {
    float y[4][64];
    float cb[64];
    float cr[64];
};

void LoadMcu(const ColorImage& image, int x0, int y0, Mcu* m) {
    float cb_full[16][16], cr_full[16][16];
    const int w = image.width(), h = image.height();
    for (int dy = 0; dy < 16; ++dy) {
        const Rgb8* row = image.row(std::min(y0 + dy, h - 1));
        for (int dx = 0; dx < 16; ++dx) {
            const Rgb8 p = row[std::min(x0 + dx, w - 1)];
            const float r = p.r, g = p.g, b = p.b;
            m->y[(dy / 8) * 2 + dx / 8][(dy % 8) * 8 + dx % 8] =
                0.299f * r + 0.587f * g + 0.114f * b - 128.0f;
            cb_full[dy][dx] = -0.168736f * r - 0.331264f * g + 0.5f * b;
            cr_full[dy][dx] = 0.5f * r - 0.418688f * g - 0.081312f * b;
        }
    }
    for (int dy = 0; dy < 8; ++dy) {
        for (int dx = 0; dx < 8; ++dx) {
            const int sy = 2 * dy, sx = 2 * dx;
            m->cb[dy * 8 + dx] = 0.25f * (cb_full[sy][sx] + cb_full[sy][sx + 1] +
                                          cb_full[sy + 1][sx] + cb_full[sy + 1][sx + 1]);
            m->cr[dy * 8 + dx] = 0.25f * (cr_full[sy][sx] + cr_full[sy][sx + 1] +
                                          cr_full[sy + 1][sx] + cr_full[sy + 1][sx + 1]);
        }
    }
}

}  // namespace

std::vector<std::uint8_t> EncodeJpeg(const ColorImage& image, int quality) {
    SGF_ASSERT(!image.empty() && image.width() < 65536 && image.height() < 65536);
    SGF_ASSERT(quality >= 1 && quality <= 100);
    static const HuffTable dc_luma = BuildHuffman(kDcLumaBits.data(), kDcValues.data());
    static const HuffTable ac_luma = BuildHuffman(kAcLumaBits.data(), kAcLumaValues.data());
    static const HuffTable dc_chroma = BuildHuffman(kDcChromaBits.data(), kDcValues.data());
    static const HuffTable ac_chroma = BuildHuffman(kAcChromaBits.data(), kAcChromaValues.data());
    const std::array<int, 64> ql = ScaledQuant(kLumaQuant, quality);
    const std::array<int, 64> qc = ScaledQuant(kChromaQuant, quality);
    const std::array<float, 64> dl = Divisors(ql), dcd = Divisors(qc);

    std::vector<std::uint8_t> out;
    out.reserve(static_cast<std::size_t>(image.width()) * image.height() / 4 + 1024);
    Writer w(&out);
    WriteHeaders(w, image.width(), image.height(), ql, qc);
    int prev_y = 0, prev_cb = 0, prev_cr = 0;
    Mcu mcu;
    for (int y0 = 0; y0 < image.height(); y0 += 16) {
        for (int x0 = 0; x0 < image.width(); x0 += 16) {
            LoadMcu(image, x0, y0, &mcu);
            for (auto& block : mcu.y) prev_y = CodeBlock(w, block, dl, prev_y, dc_luma, ac_luma);
            prev_cb = CodeBlock(w, mcu.cb, dcd, prev_cb, dc_chroma, ac_chroma);
            prev_cr = CodeBlock(w, mcu.cr, dcd, prev_cr, dc_chroma, ac_chroma);
        }
    }
    w.Flush();
    w.Word(0xffd9);
    return out;
}

}  // namespace sgf::synth
