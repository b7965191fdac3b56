#pragma once
// The rwm validation cases (gtest assertions inside); tier_quick.cpp and tier_full.cpp run them
// under distinct test names with their tier's sizes.

namespace rwmi::validation {

void validate_point_source_no_flow();        // §3.1, Eq. 31
void validate_point_source_constant_flow();  // §3.1, Eq. 34
void validate_closed_box_uniform();          // reflecting walls keep a uniform cloud uniform
void validate_wall_images();                 // point source near a wall, method of images

}  // namespace rwmi::validation
