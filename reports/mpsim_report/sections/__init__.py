"""The report's sections, one module per part of the document. Each section is a function of the
Report (reports/mpsim_report/report.py), which holds the results, the analyses and the lines
written so far; Report.build calls them in the document's order."""
