//! capillary
