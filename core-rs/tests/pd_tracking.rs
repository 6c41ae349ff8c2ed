//! PD tracking chapter (`pd_tracking`): the PD law, gains and controller ([`pd`]) and the lab
//! tracking clips in its rapier world ([`track`]); `pantin pd_tracking bench` against `track`
//! ([`cli`]).

#[path = "pd_tracking/cli.rs"]
mod cli;
#[path = "common/pantin_cli.rs"]
mod pantin_cli;
#[path = "pd_tracking/pd.rs"]
mod pd;
#[path = "pd_tracking/track.rs"]
mod track;
