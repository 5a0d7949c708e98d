"""File formats: ground-truth CSVs (ours and OTB's), keypoint rows, hand-mask files, clips
(video, truth and contact sheet) and outputs that never destroy an input."""
