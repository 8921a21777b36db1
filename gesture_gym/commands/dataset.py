"""`gesture-gym dataset list|show|merge|delete|path`: the class's datasets of human play (Minari format)."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("dataset", help="the datasets of the class's play (Minari): list, show, merge, delete",
                       description="Datasets of human play, one Minari dataset per NAME in the data "
                       "folder, written by `play --dataset NAME` and `replay ... --dataset NAME`.")
    verbs = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    verbs.add_parser("list", help="the datasets kept: env, episodes, steps, players, size")
    show = verbs.add_parser("show", help="one dataset: its episodes, players, mappings and returns")
    show.add_argument("name")
    show.add_argument("--json", action="store_true", help="as JSON")
    merge = verbs.add_parser("merge", help="copy the episodes of several datasets into one (new or existing)")
    merge.add_argument("sources", nargs="+", metavar="NAME")
    merge.add_argument("--into", required=True, metavar="NAME", help="the dataset to add them to")
    delete = verbs.add_parser("delete", help="delete a dataset and every episode in it")
    delete.add_argument("name")
    verbs.add_parser("path", help="the folder the datasets are in (a MINARI_DATASETS_PATH)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gesture_gym.datasets import store

    out = sys.stdout.write
    if args.verb != "path":
        store.require_minari()
    if args.verb == "path":
        out(f"{store.root()}\n")
    elif args.verb == "list":
        names = store.names()
        if not names:
            out(f"no datasets in {store.root()}: `play --dataset NAME` or `replay CLIP --dataset NAME` "
                "makes one\n")
            return 0
        out(f"{'name':24} {'env':12} {'episodes':>8} {'steps':>8} {'players':>7} {'size':>10}\n")
        for name in names:
            i = store.info(name)
            out(f"{i.name:24} {i.env:12} {i.episodes:8d} {i.steps:8d} {i.players:7d} {i.size_kb:8.1f} KB\n")
        out(f"in {store.root()} (Minari: MINARI_DATASETS_PATH={store.root()}, load_dataset('NAME-v0'))\n")
    elif args.verb == "show":
        d = store.describe(store.check_name(args.name))
        if args.json:
            out(store.dumps(d) + "\n")
            return 0
        out(f"{d['name']}: {d['env']} ({d['env_id']}), {d['episodes']} episodes, {d['steps']} steps; "
            f"Minari {d['minari_id']} in {d['path']}\n")
        for r in d["rows"]:
            end = "terminated" if r["terminated"] else "truncated" if r["truncated"] else ""
            out(f"  {r['episode']:4d}  {r['player'][:20]:20} {r['mapping']:10} {r['source']:7} "
                f"seed {r['seed']!s:>5} {r['steps']:5d} steps  return {r['return']:10.2f}  {end}\n")
    elif args.verb == "merge":
        for name in [*args.sources, args.into]:
            store.check_name(name)
        total = store.merge(args.sources, args.into)
        out(f"{args.into}: {total} episodes\n")
    elif args.verb == "delete":
        store.delete(store.check_name(args.name))
        out(f"deleted dataset {args.name!r} and every episode in it\n")
    return 0
