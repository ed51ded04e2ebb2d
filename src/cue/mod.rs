//! Pre-shape sources behind one trait: blind, visual learner, oracle.
