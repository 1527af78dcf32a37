"""The bake's pure rules (bake_logic): target UV maps under decals, file names."""

import os

import numpy as np
import pytest

from dgpc_decal import bake_logic as logic


def quads_uv(n, scale=1.0, offset=(0.0, 0.0)):
    """An n x n grid of quads, each face's UVs its square of [0, 1]^2 (times scale, plus offset)."""
    uv, offsets = [], [0]
    for j in range(n):
        for i in range(n):
            for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                uv.append(((i + di) / n * scale + offset[0], (j + dj) / n * scale + offset[1]))
            offsets.append(offsets[-1] + 4)
    return np.array(uv), np.array(offsets)


def test_dilate_grows_one_ring_per_step_into_allowed_texels_only():
    data = np.zeros((7, 7, 2))
    filled = np.zeros((7, 7), dtype=bool)
    filled[3, 3] = True
    data[3, 3] = (2.0, 4.0)
    allowed = np.ones((7, 7), dtype=bool)
    allowed[:, 6] = False  # a column it may not touch
    out = logic.dilate(data, filled, allowed, 2)
    ring = np.zeros((7, 7), dtype=bool)
    ring[1:6, 1:6] = True  # Chebyshev distance <= 2 from (3, 3)
    np.testing.assert_array_equal(out[ring], np.tile((2.0, 4.0), (25, 1)))  # a constant stays constant
    np.testing.assert_array_equal(out[~ring], 0.0)
    # Two sources: a texel between them takes their mean; a filled texel never changes.
    data = np.zeros((1, 3, 1))
    data[0, 0], data[0, 2] = 1.0, 3.0
    filled = np.array([[True, False, True]])
    out = logic.dilate(data, filled, ~filled, 5)
    np.testing.assert_array_equal(out[0, :, 0], (1.0, 2.0, 3.0))
    assert logic.dilate(data, filled, np.zeros((1, 3), dtype=bool), 3)[0, 1, 0] == 0.0  # not allowed: kept
    with pytest.raises(ValueError, match="share height and width"):
        logic.dilate(np.zeros((2, 2, 1)), np.zeros((2, 3), dtype=bool), np.zeros((2, 2), dtype=bool), 1)


def test_a_clean_layout_passes():
    uv, offsets = quads_uv(4)
    check = logic.check_target_uv(uv, offsets, [5, 6], 64)
    assert check.ok and not check.warnings and check.overlapping_other_faces == 0


def test_texel_claims_cover_the_square_once():
    uv, offsets = quads_uv(4)
    texels, faces = logic.texel_claims(uv, offsets, 32)
    # No texel centre is claimed twice; every one is claimed except those on the fan
    # diagonals (x == y inside each quad: 8 per quad), which lie on an edge.
    assert len(np.unique(texels)) == len(texels) == 32 * 32 - 16 * 8
    # Face of texel (x, y) is the quad (x // 8, y // 8).
    x, y = texels % 32, texels // 32
    np.testing.assert_array_equal(faces, (y // 8) * 4 + x // 8)


def test_outside_unit_square_under_a_decal_is_refused_naming_the_faces():
    uv, offsets = quads_uv(4, scale=1.5)  # faces with i or j == 3 reach past 1
    check = logic.check_target_uv(uv, offsets, [0, 15], 64, "Asset")
    assert not check.ok and check.outside_faces == [15]
    assert "'Asset'" in check.errors[0] and "faces 15" in check.errors[0]
    # Not under a decal: fine.
    assert logic.check_target_uv(uv, offsets, [0, 1], 64).ok


def test_stacked_islands_refused_under_a_decal_and_warned_elsewhere():
    a_uv, a_off = quads_uv(2, scale=0.5)           # faces 0..3 on [0, 0.5]^2
    b_uv, b_off = quads_uv(2, scale=0.5)           # faces 4..7 stacked on them
    c_uv, c_off = quads_uv(2, scale=0.5, offset=(0.5, 0.5))  # faces 8..11 on their own
    uv = np.concatenate([a_uv, b_uv, c_uv])
    offsets = np.concatenate([a_off, b_off[1:] + a_off[-1], c_off[1:] + a_off[-1] + b_off[-1]])
    # A decal on face 9 (own space): only a warning for the 8 stacked faces.
    check = logic.check_target_uv(uv, offsets, [9], 64)
    assert check.ok and check.overlapping_other_faces == 8 and "8 faces" in check.warnings[0]
    # A decal on face 5 (stacked on face 1): refused, naming face 5 and its partner face 1.
    check = logic.check_target_uv(uv, offsets, [5], 64)
    assert not check.ok and (5, 1) in check.overlapping_decal_faces
    assert "faces 5" in check.errors[0] and "face 5 shares texels with face 1" in check.errors[0]


def test_mirrored_island_overlaps_are_found():
    uv, offsets = quads_uv(1, scale=0.5)
    mirrored = uv.copy()
    mirrored[:, 0] = 0.5 - mirrored[:, 0]          # the same square, mirrored (reversed winding)
    uv2 = np.concatenate([uv, mirrored])
    offsets2 = np.array([0, 4, 8])
    assert [tuple(p) for p in logic.shared_texels(uv2, offsets2, 16)] == [(0, 1)]
    assert not logic.check_target_uv(uv2, offsets2, [1], 16).ok


def test_adjacent_faces_sharing_an_edge_do_not_overlap():
    # Triangles whose shared diagonal passes through texel centres (x == y) claim none of them twice.
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 0], [1, 1], [0, 1]], dtype=float)
    assert len(logic.shared_texels(uv, np.array([0, 3, 6]), 16)) == 0


def test_bad_input_names_faces():
    uv, offsets = quads_uv(2)
    uv[5] = np.nan
    with pytest.raises(ValueError, match="faces 1"):
        logic.check_target_uv(uv, offsets, [0], 16)
    with pytest.raises(ValueError, match="fewer than 3"):
        logic.fan_triangles(np.array([0, 4, 6]))


def test_file_names_never_overwrite_other_files(tmp_path):
    folder = str(tmp_path)
    first = logic.file_path(folder, "Suzanne.001", "COLOR", os.path.exists)
    assert first == os.path.join(folder, "Suzanne.001_color.png")
    open(first, "w").close()  # the user's own file of that name
    assert logic.file_path(folder, "Suzanne.001", "COLOR", os.path.exists) == os.path.join(folder, "Suzanne.001_color_2.png")
    # A file an earlier bake of this object wrote is replaced.
    assert logic.file_path(folder, "Suzanne.001", "COLOR", os.path.exists, ours=[first]) == first
    assert logic.safe_stem("a/b c:d") == "a_b_c_d" and logic.safe_stem("..") == "object"
    assert logic.image_name("Cube", "ROUGHNESS") == "Cube baked roughness"


def test_channels_are_checked_and_ordered():
    assert logic.parse_channels({"emission", "COLOR"}) == ["COLOR", "EMISSION"]
    with pytest.raises(ValueError, match="'SPECULAR'"):
        logic.parse_channels(["SPECULAR"])
    with pytest.raises(ValueError, match="no channel"):
        logic.parse_channels([])


# An L-shaped hexagon (its corner ring starting where the fan from corner 0 reaches outside it)
# and the square in its notch: they touch, they do not overlap.
L_FACE = np.array([(2, 0), (2, 1), (1, 1), (1, 2), (0, 2), (0, 0)]) / 2.0
NOTCH = np.array([(1, 1), (2, 1), (2, 2), (1, 2)]) / 2.0
L_TRIANGLES = (np.array([[1, 2, 0], [2, 5, 0], [2, 3, 5], [3, 4, 5], [6, 7, 8], [6, 8, 9]]),
               np.array([0, 0, 0, 0, 1, 1]))  # a valid tessellation (what Blender's loop triangles give)


def test_a_concave_face_is_checked_by_its_own_triangles_not_its_fan():
    uv, offsets = np.concatenate([L_FACE, NOTCH]), np.array([0, 6, 10])
    assert logic.check_target_uv(uv, offsets, [0, 1], 64, triangles=L_TRIANGLES).ok
    texels, faces = logic.texel_claims(uv, offsets, 64, L_TRIANGLES)
    assert len(np.unique(texels)) == len(texels) and faces[texels == 50 * 64 + 40].tolist() == [1]  # in the notch
    # The square moved into the L does overlap it: refused, naming the faces.
    moved = np.concatenate([L_FACE, NOTCH - 0.25])
    check = logic.check_target_uv(moved, offsets, [1], 64, triangles=L_TRIANGLES)
    assert not check.ok and check.overlapping_decal_faces == [(1, 0)]
