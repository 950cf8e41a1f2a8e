//! diarc-sim
