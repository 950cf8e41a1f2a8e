//! diarc-py
