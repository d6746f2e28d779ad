//! Runs: full dynamics and RK4 at one consistent state, and speed and acceleration spikes.

mod corners;
mod dynamics;
mod fastest;
mod spikes;
