// Evidence for the I/O library choice (docs/ARCHITECTURE.md, I/O module, issue 11): does
// nifticlib or MetaIO do what VirEn's own NIfTI and MetaImage parsers are tested for? Each case
// writes its file, calls the library and prints its answer and the process's peak virtual and
// resident memory (VmPeak, VmHWM), so that an allocation of a declared size shows. Run one case
// per process for the memory figures (N1, N2, N3, N4, M1, M2gen then M2, M3, M4, M5):
//   g++ -std=c++17 -O1 tools/io_library_probe.cpp -I/usr/include/nifti \
//     -I/usr/include/vtk-9.1/vtkmetaio -I/usr/include/vtk-9.1 -lnifti2 -lznz -lvtkmetaio-9.1 -lz \
//     -o /tmp/io_library_probe
//   for c in N1 N2 N3 N4 M1 M2gen M2 M3 M4 M5; do /tmp/io_library_probe /tmp $c 2>/dev/null; done
#include <nifti2_io.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "metaImage.h"

static long statusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::strlen(key) + 1));
  return -1;
}
static void mem(const char* what) {
  std::cout << "  [" << what << "] VmPeak " << statusKb("VmPeak") / 1024 << " MB, VmHWM "
            << statusKb("VmHWM") / 1024 << " MB\n";
}
static void writeFile(const std::string& p, const std::string& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), b.size());
}
static std::string niftiHeader(int nx, int ny, int nz, float sx, float sy, float sz, bool oblique) {
  nifti_1_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 348;
  h.dim[0] = 3;
  h.dim[1] = nx;
  h.dim[2] = ny;
  h.dim[3] = nz;
  for (int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = DT_INT16;
  h.bitpix = 16;
  h.pixdim[0] = 1;
  h.pixdim[1] = sx;
  h.pixdim[2] = sy;
  h.pixdim[3] = sz;
  h.vox_offset = 352;
  h.scl_slope = 1;
  h.xyzt_units = NIFTI_UNITS_MM;
  h.sform_code = 1;
  // sform: a mirrored, rotated frame (RAS): column 0 = -sx * (cos30, sin30, 0).
  const double c = oblique ? 0.8660254037844386 : 1, s = oblique ? 0.5 : 0;
  float m[3][4] = {{float(-sx * c), float(-sy * -s), 0, 10},
                   {float(-sx * s), float(-sy * c), 0, 20},
                   {0, 0, sz, 30}};
  std::memcpy(h.srow_x, m[0], 16);
  std::memcpy(h.srow_y, m[1], 16);
  std::memcpy(h.srow_z, m[2], 16);
  std::memcpy(h.magic, "n+1", 4);
  std::string b(reinterpret_cast<const char*>(&h), 348);
  b.append(4, '\0');
  return b;
}
static std::string gz(const std::string& raw) {
  uLongf n = compressBound(raw.size()) + 64;
  std::string out(n, '\0');
  z_stream zs{};
  deflateInit2(&zs, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  zs.next_in = (Bytef*)raw.data();
  zs.avail_in = raw.size();
  zs.next_out = (Bytef*)out.data();
  zs.avail_out = n;
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp/wt-io-probe";
  const std::string only = argc > 2 ? argv[2] : "";
  auto run = [&](const char* c) { return only.empty() || only == c; };
  std::cout << std::unitbuf;
  nifti_set_debug_level(1);
  std::cout << "== nifticlib "
            << "3.0.1"
            << "\n";
  mem("start");
  if (run("N1")) {  // N1: a header declaring 4 GiB of voxels in a 362-byte file.
    std::string b = niftiHeader(2048, 2048, 512, 1, 1, 1, false) + std::string(10, '\0');
    writeFile(dir + "/bomb.nii", b);
    nifti_image* nim = nifti_image_read((dir + "/bomb.nii").c_str(), 1);
    std::cout << "N1 bomb.nii (4 GiB declared, 362-byte file), read_data=1: "
              << (nim ? (nim->data ? "image WITH data" : "image without data") : "NULL") << "\n";
    mem("after N1");
    if (nim) nifti_image_free(nim);
  }
  if (run("N2")) {  // N2: gzip truncated: 64^3 int16, the compressed stream cut at half.
    std::string raw = niftiHeader(64, 64, 64, 1, 1, 1, false);
    std::string vox(64 * 64 * 64 * 2, '\0');
    for (size_t i = 0; i < vox.size(); ++i) vox[i] = char(i * 7 + i / 13);
    std::string z = gz(raw + vox);
    writeFile(dir + "/trunc.nii.gz", z.substr(0, z.size() / 2));
    nifti_image* nim = nifti_image_read((dir + "/trunc.nii.gz").c_str(), 1);
    std::cout << "N2 trunc.nii.gz (half the stream), read_data=1: "
              << (nim ? (nim->data ? "image WITH data (truncation not reported)" : "image, no data")
                      : "NULL (refused)")
              << "\n";
    if (nim) nifti_image_free(nim);
    // Header only, then our own buffer: nifti_read_collapsed_image into a caller buffer.
    nim = nifti_image_read((dir + "/trunc.nii.gz").c_str(), 0);
    std::vector<char> buf(vox.size());
    // A malloc'ed buffer here: on a failed read the library free()s the caller's buffer.
    void* data = std::malloc(vox.size());
    int64_t dims[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
    const int64_t got = nim ? nifti_read_collapsed_image(nim, dims, &data) : -2;
    std::cout << "N2b header-only + nifti_read_collapsed_image into our buffer: returns " << got
              << " (of " << vox.size() << " bytes); our buffer afterwards: "
              << (data ? "still ours" : "FREED by the library (pointer set to NULL)") << "\n";
    if (nim) nifti_image_free(nim);
    writeFile(dir + "/full.nii.gz", z);
    nim = nifti_image_read((dir + "/full.nii.gz").c_str(), 0);
    data = std::malloc(vox.size());
    void* mine = data;
    const int64_t got2 = nim ? nifti_read_collapsed_image(nim, dims, &data) : -2;
    std::cout << "N2c the complete .nii.gz the same way: returns " << got2
              << ", into our buffer: " << (data == mine ? "yes" : "no")
              << ", bytes equal: " << (data && std::memcmp(data, vox.data(), vox.size()) == 0)
              << "\n";
    if (nim) nifti_image_free(nim);
  }
  if (run("N3")) {  // N3: direction of a mirrored oblique sform.
    std::string b = niftiHeader(4, 3, 2, 0.7f, 0.8f, 1.5f, true) + std::string(4 * 3 * 2 * 2, '\0');
    writeFile(dir + "/oblique.nii", b);
    nifti_image* nim = nifti_image_read((dir + "/oblique.nii").c_str(), 0);
    std::cout << "N3 oblique sform: sto_xyz row 0 = " << nim->sto_xyz.m[0][0] << " "
              << nim->sto_xyz.m[0][1] << " " << nim->sto_xyz.m[0][2] << " " << nim->sto_xyz.m[0][3]
              << "; dx dy dz = " << nim->dx << " " << nim->dy << " " << nim->dz << "\n";
    nifti_image_free(nim);
  }
  if (run("N4")) {  // N4: file shorter than the voxels it declares (raw .nii), read_data=1.
    std::string b = niftiHeader(64, 64, 64, 1, 1, 1, false) + std::string(1000, '\0');
    writeFile(dir + "/short.nii", b);
    nifti_image* nim = nifti_image_read((dir + "/short.nii").c_str(), 1);
    std::cout << "N4 short.nii, read_data=1: "
              << (nim ? (nim->data ? "image WITH data" : "image, no data") : "NULL (refused)")
              << "\n";
    if (nim) nifti_image_free(nim);
  }
  mem("after nifti");

  std::cout << "== MetaIO (vtkmetaio, VTK 9.1)\n";
  if (run("M1")) {  // M1: a header declaring 4 GiB in a tiny file.
    writeFile(dir + "/bomb.mha",
              "ObjectType = Image\nNDims = 3\nDimSize = 2048 2048 512\nElementType = MET_SHORT\n"
              "ElementDataFile = LOCAL\n" +
                  std::string(10, '\0'));
    vtkmetaio::MetaImage m;
    const bool ok = m.Read((dir + "/bomb.mha").c_str(), true);
    std::cout << "M1 bomb.mha (4 GiB declared, tiny file), Read(readElements=true): " << ok << "\n";
    mem("after M1");
  }
  if (run("M2") || only == "M2gen") {  // M2: compressed data: 64 MB of int16, CompressedData =
                                       // True. Peak memory of the read.
    const int n = 256;
    if (only != "M2") {  // write the file; M2 alone measures the read in a fresh process
      std::string vox(size_t(n) * n * 512 * 2, '\0');
      {
        unsigned x = 12345;
        for (size_t i = 0; i < vox.size(); ++i) {
          x = x * 1103515245u + 12345u;
          vox[i] = char((i & 1) ? (x >> 28) : (x >> 16));
        }
      }
      uLongf clen = compressBound(vox.size());
      std::string c(clen, '\0');
      compress2((Bytef*)c.data(), &clen, (const Bytef*)vox.data(), vox.size(), 1);
      c.resize(clen);
      writeFile(dir + "/big.mha",
                "ObjectType = Image\nNDims = 3\nDimSize = 256 256 512\nElementType = MET_SHORT\n"
                "CompressedData = True\nCompressedDataSize = " +
                    std::to_string(c.size()) + "\nElementDataFile = LOCAL\n" + c);
      std::string().swap(vox);
      std::string().swap(c);
    }
    if (only != "M2") return 0;  // the file is written; measure in a fresh process (M2 again)
    const long before = statusKb("VmHWM");
    std::vector<char> buf(size_t(n) * n * 512 * 2);
    for (size_t i = 0; i < buf.size(); i += 4096) buf[i] = 1;  // touch: the volume itself
    const long withVolume = statusKb("VmHWM");
    vtkmetaio::MetaImage m;
    const bool ok = m.Read((dir + "/big.mha").c_str(), true, buf.data());
    std::cout << "M2 big.mha (64 MiB volume, zlib, read into our buffer): ok " << ok
              << ", peak above the volume " << (statusKb("VmHWM") - withVolume) / 1024
              << " MB (volume " << (withVolume - before) / 1024 << " MB)\n";
  }
  if (run("M3")) {  // M3: truncated raw data.
    writeFile(dir + "/short.mha",
              "ObjectType = Image\nNDims = 3\nDimSize = 64 64 64\nElementType = MET_SHORT\n"
              "ElementDataFile = LOCAL\n" +
                  std::string(1000, '\0'));
    vtkmetaio::MetaImage m;
    const bool ok = m.Read((dir + "/short.mha").c_str(), true);
    std::cout << "M3 short.mha (1000 of 524288 bytes), Read: returns " << ok << "\n";
  }
  if (run("M4")) {  // M4: a data file outside the header's folder.
    writeFile(dir + "/outside.mhd",
              "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\nElementType = MET_UCHAR\n"
              "ElementDataFile = /etc/hostname\n");
    vtkmetaio::MetaImage m;
    const bool ok = m.Read((dir + "/outside.mhd").c_str(), true);
    std::cout << "M4 ElementDataFile = /etc/hostname: Read returns " << ok << " (read outside)\n";
  }
  if (run("M5")) {  // M5: direction.
    writeFile(dir + "/dir.mha",
              "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\nElementType = MET_UCHAR\n"
              "TransformMatrix = -1 0 0 0 -1 0 0 0 1\nOffset = 1 2 3\nElementSpacing = 0.5 0.5 2\n"
              "ElementDataFile = LOCAL\n" +
                  std::string(4, '\1'));
    vtkmetaio::MetaImage m;
    m.Read((dir + "/dir.mha").c_str(), false);
    std::cout << "M5 TransformMatrix kept: " << m.TransformMatrix()[0] << " "
              << m.TransformMatrix()[4] << " " << m.TransformMatrix()[8] << "\n";
  }
  return 0;
}
