#pragma once
/// Every threshold of the incremental reconstruction and segmentation (InSeg). Defaults and their
/// sources are documented in docs/PIPELINE.md.

namespace sgf::recon {

/// Depth pyramid and per-pixel geometry (vertex and normal maps) at the working level.
struct PyramidParams {
    int working_level = 2;               ///< pyramid level used for everything, >= 0 (2: 640->160)
    float downsample_depth_rel = 0.03f;  ///< children within this share of the median depth are
                                         ///< averaged into the parent, (0,1]
    bool bilateral_filter = false;       ///< bilateral filter on the working-level depth
    float bilateral_sigma_px = 1.5f;     ///< spatial sigma of the bilateral filter, working pixels
    float bilateral_sigma_m = 0.03f;     ///< range sigma of the bilateral filter, metres
    int normal_radius_px = 2;            ///< normals fit a plane over (2r+1)^2 working pixels, >= 1
    float normal_depth_rel = 0.05f;      ///< a pixel further than this share of its depth from
                                         ///< its chosen window's plane gets no normal, (0,1]
    float normal_window_switch_ratio = 2.0f;  ///< a pixel takes the best-fitting of the 9
                                              ///< windows around it instead of the centred one
                                              ///< only when its mean squared residual is this
                                              ///< many times smaller, >= 1
    bool vertex_on_plane = true;  ///< the vertex is the pixel's ray through its fitted plane
                                  ///< (denoised depth); false: the measured depth
    int normal_min_samples = 6;   ///< fewer valid window pixels: no normal, >= 3
    float depth_min_m = 0.1f;     ///< working-level depth below this is invalid, metres
    float depth_max_m = 5.0f;     ///< working-level depth beyond this is invalid, metres
};

/// Geometric frame segmentation: edges, region growing, small-region removal.
struct SegmentationParams {
    float normal_dot_min = 0.98f;            ///< concave edge below this normal dot product, [-1,1]
    float normal_dot_min_fine = 0.99f;       ///< the same at working levels 0 and 1, [-1,1]
    float convex_normal_dot_min = 0.95f;     ///< convex edge below this normal dot product; -1 =
                                             ///< convex corners never cut, [-1,1]
    float concavity_tolerance_rel = 0.001f;  ///< a pixel pair counts as concave only when
                                             ///< (n_i - n_j).(v_i - v_j) < -this * z_i (metres;
                                             ///< noise margin), >= 0
    float plane_dist_rel = 0.002f;  ///< depth edge when either of two neighbours is further than
                                    ///< this times z^2 (z in metres) from the other's tangent
                                    ///< plane, 1/m, > 0
    float depth_jump_rel = 0.1f;    ///< depth edge when neighbouring depths differ by more than
                                    ///< this share, (0,1]
    /// A colour step lies between neighbours whose RGB (0-255 each) differ by more than this
    /// Euclidean distance; 0 = geometry only, >= 0; docs/PIPELINE.md, "Colour parts"
    float color_step_max = 30.0f;
    /// With color_step_max > 0 and this > 0, colour splits whole regions instead of cutting
    /// between pixels: a geometric region is divided only into colour parts of at least this
    /// many working pixels whose mean colours differ by at least color_part_mean_min; smaller
    /// colour pieces (texture, noise, shading) go back to the nearest such part. 0 = every
    /// colour step stops region growing (the "Colour steps" option), >= 0
    int color_part_px_min = 100;
    float color_part_mean_min = 20.0f;  ///< RGB distance between two parts' mean colours, >= 0
    bool eight_connected = false;       ///< region growing over 8 neighbours instead of 4
    int min_region_px = 30;           ///< smaller regions are unlabelled (0), working pixels, >= 1
    int edge_fill_iterations = 2;     ///< edge pixels join the best adjacent region this many
                                      ///< pixels deep, >= 0
    bool edge_fill_on_plane = false;  ///< ... only a region whose tangent plane they lie on
                                      ///< (within plane_dist_rel * z^2); docs/PIPELINE.md
};

/// Projective association and surfel fusion.
struct FusionParams {
    int index_map_scale = 4;             ///< index map resolution / working resolution, >= 1
    float assoc_depth_rel = 0.03f;       ///< association window: |z_surfel - z_pixel| < this * z +
                                         ///< assoc_depth_abs_m, (0,1]
    float assoc_depth_abs_m = 0.01f;     ///< constant part of the association window, metres
    float assoc_normal_dot_min = 0.26f;  ///< association needs normal dot above this
                                         ///< (cos 75 deg), [-1,1]
    float confidence_max = 100.0f;       ///< confidence stops growing here, > stable_confidence
    float stable_confidence = 2.0f;      ///< surfels become stable at this confidence
                                         ///< (observations), > 0
    int unstable_timeout_frames = 30;    ///< unstable surfels unseen this long are removed, >= 1
    float radius_scale = 0.71f;          ///< new surfel radius = this * z / f / max(cos, 0.3), > 0
    /// A pixel without a match in its own index cells makes no new surfel when its point lies
    /// on the disk of a surfel landing in the cells of its 8 neighbouring pixels (within the
    /// association window) whose radius is at most this times the new surfel's: the map does
    /// not densify where it is already as fine as this view. 0 = off, >= 0
    float cover_radius_ratio = 0.0f;
};

/// Label propagation from frame regions to global segments, and merging.
struct PropagationParams {
    float overlap_ratio_min = 0.3f;      ///< a region takes a global label covering at least this
                                         ///< share of its associated pixels, (0,1]
    int overlap_px_min = 4;              ///< ... and at least this many pixels, >= 1
    float merge_ratio_min = 0.3f;        ///< a second label covering this share of a region's
                                         ///< associated pixels counts as overlapping it, (0,1]
    int merge_confidence = 3;            ///< labels sharing one region in this many frames in a
                                         ///< row (frames where both are seen apart reset the
                                         ///< count) merge, >= 1
    float merge_label_share_min = 0.5f;  ///< a region counts as sharing two labels only when it
                                         ///< holds at least this share of each label's
                                         ///< associated pixels in the frame, (0,1]
    int new_segment_px_min = 50;         ///< a region without a label of its own starts a new
                                         ///< segment only with this many working pixels (else its
                                         ///< surfels stay unlabelled for now), >= 1
    int split_region_px_min = 120;       ///< a region of at least this many working pixels
                                         ///< whose label is taken by a region with more overlap
                                         ///< starts a new segment; smaller ones share it, >= 1
    float label_confidence_max = 10.0f;  ///< label confidence stops growing here, >= 1
    /// Fragments: a segment with at most this many stable surfels fragment_age_frames after
    /// it was created loses its label (its surfels become unlabelled; the segment is removed).
    /// Keep it below new_segment_px_min. 0 = keep every segment, >= 0
    int fragment_surfels_max = 30;
    int fragment_age_frames = 30;    ///< frames since the segment was created, >= 1
    int fragment_check_frames = 10;  ///< look for fragments every this many frames, >= 1
    /// At the end of a sequence (InSeg::FinishSequence), also drop the fragments younger than
    /// fragment_age_frames: no later frame can grow them.
    bool fragments_at_end = true;
    /// A region that would start a new segment first continues one it already overlaps that
    /// was created fewer than this many frames ago (a split in progress, whose new label is
    /// still too small to qualify), instead of starting another each frame. 0 = off, >= 0
    int young_segment_frames = 30;
};

/// All parameters of InSeg.
struct ReconParams {
    PyramidParams pyramid;
    SegmentationParams segmentation;
    FusionParams fusion;
    PropagationParams propagation;
    /// The pixel-count thresholds above (min_region_px, overlap_px_min, new_segment_px_min,
    /// split_region_px_min) and fragment_surfels_max (surfels grow with the working area too)
    /// are tuned for a working image of this many pixels (160x120) and are
    /// scaled by the actual working area, so other levels keep the same thresholds in surface
    /// terms; 0 = use them as given.
    int threshold_reference_px = 160 * 120;
};

/// `params` with its pixel-count thresholds scaled for a working image of `working_px` pixels
/// (see ReconParams::threshold_reference_px); each threshold stays >= 1.
ReconParams ScaledForWorkingArea(const ReconParams& params, long long working_px);

}  // namespace sgf::recon
