//! Knockdown: a running robot is toppled by a random push on its head; once it has settled,
//! the resting posture is classified. This produces the paper's initial positions.
