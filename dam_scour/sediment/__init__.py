"""The sediment model: bed columns, rheology, hold and release, the bed-load limit,
settling and the bed measure, entering the time loop through closures.py
(docs/sediment_model.md)."""
