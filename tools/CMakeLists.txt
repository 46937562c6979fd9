# tools: added by the tools issue
