#pragma once
// One laser scan on disk.
// Binary (.scan): 8-byte magic "CTXSCAN1", uint32 little-endian beam count, then that many float32
// little-endian ranges. NaN = dropout, +inf = no return.
// CSV (.csv): one line of comma-separated ranges; "nan" and "inf" as above.
// Ground-truth beam ids (.beams): magic "CTXBEAM1", uint32 count, uint16 instance ids (0 = none).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ctxmap::io {

void write_scan_binary(const std::filesystem::path& path, const std::vector<float>& ranges);
void write_scan_csv(const std::filesystem::path& path, const std::vector<float>& ranges);
// Chooses the format by extension (.scan or .csv). Errors name the file (and line for CSV).
std::vector<float> read_scan(const std::filesystem::path& path);
// Beam count from the header (binary) or by counting fields (CSV), without keeping the data.
std::size_t read_scan_size(const std::filesystem::path& path);

void write_beam_ids(const std::filesystem::path& path, const std::vector<std::uint16_t>& ids);
std::vector<std::uint16_t> read_beam_ids(const std::filesystem::path& path);
// Beam count from the header of a .beams file, checked against the file size.
std::size_t read_beam_count(const std::filesystem::path& path);

// The in-memory forms behind the functions above; `name` is the file named in errors.
std::string encode_scan_binary(const std::vector<float>& ranges);
std::string encode_scan_csv(const std::vector<float>& ranges);
std::vector<float> decode_scan_binary(std::string_view bytes, const std::string& name);
std::vector<float> decode_scan_csv(std::string_view text, const std::string& name);
std::string encode_beam_ids(const std::vector<std::uint16_t>& ids);
std::vector<std::uint16_t> decode_beam_ids(std::string_view bytes, const std::string& name);

}  // namespace ctxmap::io
