// The fragment catalogue in a particle file: the /fragments group that fof
// writes and fourpop reads (layout in docs/fof-fourpop.md).
#pragma once
#include <hdf5.h>

#include <string>

#include "fragments.hpp"

namespace dustsph {

// How the catalogue was made, stored as attributes of /fragments.
struct CatalogueInfo {
  double linking_length = 0;  // l [m]
  double rho_s = 0;           // matrix density used for phi [kg/m^3]
};

void write_catalogue(hid_t file, const FragmentCatalogue& cat, const CatalogueInfo& info);

// Reads and validates /fragments of `file` (opened from `path`): every
// dataset present with F rows, F > 0, finite values, positive counts and
// masses. A file without /fragments is an error naming it.
FragmentCatalogue read_catalogue(hid_t file, const std::string& path);

}  // namespace dustsph
