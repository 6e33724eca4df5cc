// JPEG encoding through libjpeg (see jpeg_encoder.hpp).
#include "synth/jpeg_encoder.hpp"

#include <csetjmp>
#include <cstdio>
#include <stdexcept>
#include <string>

// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace mapunc::synth {
namespace {

struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void OnError(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

void OnMessage(j_common_ptr, int) {}  // warnings and traces stay quiet

}  // namespace

struct JpegEncoder::Impl {
  // The destination manager writes into `out`, growing it as needed.
  struct Destination {
    jpeg_destination_mgr pub;
    std::vector<uint8_t>* out;
  };

  static void Init(j_compress_ptr c) {
    auto* d = reinterpret_cast<Destination*>(c->dest);
    d->out->resize(d->out->capacity() > 0 ? d->out->capacity() : size_t{1} << 20);
    d->pub.next_output_byte = d->out->data();
    d->pub.free_in_buffer = d->out->size();
  }
  static boolean Grow(j_compress_ptr c) {
    auto* d = reinterpret_cast<Destination*>(c->dest);
    const size_t used = d->out->size();  // the whole buffer is full when this is called
    d->out->resize(used * 2);
    d->pub.next_output_byte = d->out->data() + used;
    d->pub.free_in_buffer = d->out->size() - used;
    return TRUE;
  }
  static void Term(j_compress_ptr c) {
    auto* d = reinterpret_cast<Destination*>(c->dest);
    d->out->resize(d->out->size() - d->pub.free_in_buffer);
  }

  int quality;
  jpeg_compress_struct cinfo{};
  ErrorManager err{};
  Destination dest{};
  std::vector<uint8_t> out;
  std::vector<JSAMPROW> rows;
};

JpegEncoder::JpegEncoder(int quality) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.quality = quality;
  m.cinfo.err = jpeg_std_error(&m.err.pub);
  m.err.pub.error_exit = OnError;
  m.err.pub.emit_message = OnMessage;
  if (setjmp(m.err.jump)) throw std::runtime_error(std::string("libjpeg: ") + m.err.message);
  jpeg_create_compress(&m.cinfo);
  m.dest.pub.init_destination = Impl::Init;
  m.dest.pub.empty_output_buffer = Impl::Grow;
  m.dest.pub.term_destination = Impl::Term;
  m.dest.out = &m.out;
  m.cinfo.dest = &m.dest.pub;
}

JpegEncoder::~JpegEncoder() { jpeg_destroy_compress(&impl_->cinfo); }

const std::vector<uint8_t>& JpegEncoder::Encode(const cv::Mat& bgr) {
  Impl& m = *impl_;
  if (bgr.type() != CV_8UC3 || bgr.empty())
    throw std::runtime_error("JpegEncoder: need a non-empty 8-bit BGR image");
  if (setjmp(m.err.jump)) {
    jpeg_abort_compress(&m.cinfo);
    throw std::runtime_error(std::string("libjpeg: ") + m.err.message);
  }
  jpeg_compress_struct& c = m.cinfo;
  c.image_width = static_cast<JDIMENSION>(bgr.cols);
  c.image_height = static_cast<JDIMENSION>(bgr.rows);
  c.input_components = 3;
  c.in_color_space = JCS_EXT_BGR;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, m.quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  m.rows.resize(static_cast<size_t>(bgr.rows));
  for (int y = 0; y < bgr.rows; ++y) m.rows[y] = const_cast<JSAMPROW>(bgr.ptr<uint8_t>(y));
  while (c.next_scanline < c.image_height)
    jpeg_write_scanlines(&c, m.rows.data() + c.next_scanline, c.image_height - c.next_scanline);
  jpeg_finish_compress(&c);
  return m.out;
}

}  // namespace mapunc::synth
