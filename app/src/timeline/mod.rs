//! Story mode's data: shots ([`shot`]) and their keyframe curves ([`curve`]), sampled by a
//! pure function of time that the editor, the command line and the export share, and the
//! timeline widget that edits them ([`widget`], its state in [`view`]), and the playback its transport drives
//! ([`playback`]); [`turntable`] makes the turntable shot.

pub mod curve;
pub mod edit;
pub mod playback;
pub mod sequence;
pub mod shot;
pub mod turntable;
pub mod versioned;
pub mod view;
pub mod widget;
