#pragma once
// A dense matrix as a NumPy .npy file, for the Python side of a side-by-side benchmark.
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace beamlqr::benchmarks {

// NumPy format 1.0: magic, little-endian header length, a Python dict literal padded with
// spaces to a multiple of 64 bytes (ending in a newline), then the column-major doubles.
inline void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& M) {
  std::string header = "{'descr': '<f8', 'fortran_order': True, 'shape': (" +
                       std::to_string(M.rows()) + ", " + std::to_string(M.cols()) + "), }";
  const std::size_t preamble = 10;
  header.append(64 - (preamble + header.size() + 1) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<std::uint16_t>(header.size());
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char length_bytes[2] = {static_cast<char>(length & 0xff), static_cast<char>(length >> 8)};
  out.write(length_bytes, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(M.data()),
            static_cast<std::streamsize>(M.size() * sizeof(double)));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace beamlqr::benchmarks
