// tessera_display_oiio.so: the display module that writes image files through OpenImageIO
// (see DisplayModule.h), and reads image headers for textureinfo(). Only this module links
// OpenImageIO, so that only renders that need it pay for loading its libraries.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

#include "runtime/output/DisplayModule.h"

extern "C" __attribute__((visibility("default"))) int tessera_display_abi_version(void) {
  return TESSERA_DISPLAY_ABI_VERSION;
}

extern "C" __attribute__((visibility("default"))) int tessera_display_write(
    const TesseraDisplayImage* image, char* error, size_t errorSize) {
  try {
    auto out = OIIO::ImageOutput::create(image->format);
    if (!out)
      return tesseraDisplayFail(
          std::string("OpenImageIO has no ") + image->format + " writer: " + OIIO::geterror(),
          error, errorSize);
    OIIO::TypeDesc type = image->bits == 8    ? OIIO::TypeDesc::UINT8
                          : image->bits == 16 ? OIIO::TypeDesc::UINT16
                                              : OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(image->width, image->height, image->channelCount, type);
    spec.channelnames.clear();
    spec.alpha_channel = -1;
    spec.z_channel = -1;
    for (int i = 0; i < image->channelCount; ++i) {
      std::string name = image->channelNames[i];
      spec.channelnames.push_back(name);
      if (name == "A") spec.alpha_channel = i;
      if (name == "Z") spec.z_channel = i;
    }
    spec.x = image->originX;
    spec.y = image->originY;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = image->fullWidth;
    spec.full_height = image->fullHeight;
    spec.attribute("Software", "Tessera");
    if (image->compression) spec.attribute("compression", image->compression);
    // The values are in the file's own type already: the writer does no scaling of its own.
    if (!out->open(image->path, spec)) return tesseraDisplayFail(out->geterror(), error, errorSize);
    if (!out->write_image(type, image->pixels)) {
      std::string why = out->geterror();
      out->close();
      return tesseraDisplayFail(why, error, errorSize);
    }
    if (!out->close()) return tesseraDisplayFail(out->geterror(), error, errorSize);
    return 0;
  } catch (const std::exception& e) {
    return tesseraDisplayFail(std::string("OpenImageIO: ") + e.what(), error, errorSize);
  }
}

extern "C" __attribute__((visibility("default"))) int tessera_image_header(
    const char* path, TesseraImageHeader* header, char* error, size_t errorSize) {
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return tesseraDisplayFail(OIIO::geterror(), error, errorSize);
    const OIIO::ImageSpec& spec = in->spec();
    *header = TesseraImageHeader{};
    header->width = spec.width;
    header->height = spec.height;
    header->channels = spec.nchannels;
    std::snprintf(header->textureFormat, sizeof header->textureFormat, "%s",
                  spec.get_string_attribute("textureformat").c_str());
    header->hasWorldToCamera =
        spec.getattribute("worldtocamera", OIIO::TypeMatrix, header->worldToCamera);
    header->hasWorldToScreen =
        spec.getattribute("worldtoscreen", OIIO::TypeMatrix, header->worldToScreen);
    in->close();
    return 0;
  } catch (const std::exception& e) {
    return tesseraDisplayFail(std::string("OpenImageIO: ") + e.what(), error, errorSize);
  }
}
