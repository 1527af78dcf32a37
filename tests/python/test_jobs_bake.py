"""jobs.py: the bake, export and channel keys of a jobs file (no Blender)."""

import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "blender_scripts"))
import jobs  # noqa: E402


def parse(*job_list):
    return jobs.parse_jobs({"jobs": list(job_list)}, "j.json")


DECAL = {"point": [0, 0, 0], "size": 1, "image": "a.png"}


def test_bake_and_export_keys_per_job():
    (job,) = parse({"object": "A", "decals": [DECAL], "bake": True, "bake_uv": "UVMap", "bake_size": 256,
                    "bake_dir": "out", "export": "a.glb"})
    assert (job.bake, job.bake_uv, job.bake_size, job.bake_dir, job.export) == (True, "UVMap", 256, "out", "a.glb")
    (plain,) = parse({"object": "A", **DECAL})
    assert (plain.bake, plain.bake_uv, plain.bake_size, plain.export) == (False, None, 1024, None)


def test_channels_per_decal_entry():
    (job,) = parse({"object": "A", "decals": [
        {**DECAL, "normal": "n.png", "roughness": 0.25, "metallic": "m.png", "emission": "e.png"},
        {**DECAL, "uv_layer": "Two", "roughness": "0.5"}]})
    first, second = job.decals
    assert (first.normal, first.roughness, first.metallic, first.emission) == ("n.png", 0.25, "m.png", "e.png")
    assert first.has_channels and second.roughness == 0.5 and second.normal is None
    assert not parse({"object": "A", **DECAL})[0].decals[0].has_channels


@pytest.mark.parametrize("job, message", [
    ({"bake": "yes"}, "job 0: 'bake' must be true or false"),
    ({"bake_size": 64}, "job 0: 'bake_size' needs 'bake'"),
    ({"bake_uv": "UVMap"}, "'bake_uv' needs 'bake'"),
    ({"bake": True, "bake_size": 0}, "'bake_size' must be a whole number of texels in 1..16384, got 0"),
    ({"bake": True, "bake_size": 1.5}, "'bake_size' must be a whole number"),
    ({"export": "a.fbx"}, "'export' must name a .glb or .gltf file"),
    ({"roughness": 1.5}, "'roughness' must be an image file or a number in [0, 1], got 1.5"),
    ({"metallic": True}, "'metallic' must be an image file or a number in [0, 1], got true"),
    ({"normal": ""}, "'normal' must be a non-empty string"),
])
def test_bad_bake_and_channel_keys_name_the_key(job, message):
    with pytest.raises(jobs.UsageError) as error:
        parse({"object": "A", **DECAL, **job})
    assert message in str(error.value)


def test_a_decal_entry_may_carry_channels_without_an_image_or_a_normal_map():
    # A channel-only decal: a roughness, metallic or emission without "image" or "normal" (its mask: the
    # alpha of its first PNG, else the decal's square).
    job = parse({"object": "A", "decals": [{"point": [0, 0, 0], "size": 1, "roughness": 0.1},
                                           {"point": [0, 0, 0], "size": 1, "uv_layer": "B", "metallic": "m.png",
                                            "emission": "e.png"}]})[0]
    wet, sign = job.decals
    assert wet.image is None and wet.normal is None and wet.roughness == 0.1 and wet.has_channels
    assert sign.image is None and (sign.metallic, sign.emission) == ("m.png", "e.png") and sign.has_channels
    (single,) = parse({"object": "A", "point": [0, 0, 0], "size": 1, "metallic": 1})
    assert single.decals[0].metallic == 1.0 and single.decals[0].image is None
    # A normal-only decal (its mask: the normal map's alpha), with or without other channels.
    job = parse({"object": "A", "decals": [{"point": [0, 0, 0], "size": 1, "normal": "n.png", "roughness": 0.2}]})[0]
    decal = job.decals[0]
    assert decal.image is None and decal.normal == "n.png" and decal.roughness == 0.2 and decal.has_channels
    # The values are still checked.
    with pytest.raises(jobs.UsageError, match=r"decals\[0\]: 'roughness' must be an image file or a number"):
        parse({"object": "A", "decals": [{"point": [0, 0, 0], "size": 1, "roughness": -0.1}]})


def test_two_jobs_may_not_export_one_file():
    with pytest.raises(jobs.UsageError, match="job 1: 'export' \"a.glb\" is also the 'export' of job 0"):
        parse({"object": "A", **DECAL, "export": "a.glb"}, {"object": "B", **DECAL, "export": "a.glb"})
