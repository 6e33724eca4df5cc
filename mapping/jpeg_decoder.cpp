#include "mapping/jpeg_decoder.hpp"

#include <csetjmp>
#include <cstdio>

// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace mapunc::mapping {
namespace {

struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool warned;
};

void OnError(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

// Level -1 is a warning (corrupt data libjpeg works around); >= 0 are traces.
void OnMessage(j_common_ptr cinfo, int level) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  if (level >= 0 || err->warned) return;
  (*cinfo->err->format_message)(cinfo, err->message);
  err->warned = true;
}

}  // namespace

cv::Mat DecodeJpegGray(const uint8_t* data, size_t size, int reduction, std::string* error) {
  if (reduction != 1 && reduction != 2 && reduction != 4 && reduction != 8) {
    *error = "JPEG reduction must be 1, 2, 4 or 8, not " + std::to_string(reduction);
    return {};
  }
  jpeg_decompress_struct cinfo{};
  ErrorManager err{};
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = OnError;
  err.pub.emit_message = OnMessage;
  // Everything the jump may skip back over is declared before setjmp.
  cv::Mat out;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    *error = std::string("corrupt JPEG (libjpeg: ") + err.message + ")";
    return {};
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  if (cinfo.num_components != 1 && cinfo.num_components != 3) {
    const int n = cinfo.num_components;
    jpeg_destroy_decompress(&cinfo);
    *error = "JPEG with " + std::to_string(n) + " components (gray or YCbCr expected)";
    return {};
  }
  cinfo.out_color_space = JCS_GRAYSCALE;
  cinfo.scale_num = 1;
  cinfo.scale_denom = static_cast<unsigned int>(reduction);
  jpeg_start_decompress(&cinfo);
  out.create(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width), CV_8UC1);
  while (cinfo.output_scanline < cinfo.output_height && !err.warned) {
    JSAMPROW row = out.ptr<uint8_t>(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  if (!err.warned) jpeg_finish_decompress(&cinfo);  // warns of data after the image, too
  jpeg_destroy_decompress(&cinfo);
  if (err.warned) {
    *error = std::string("corrupt JPEG data (libjpeg: ") + err.message + ")";
    return {};
  }
  return out;
}

}  // namespace mapunc::mapping
